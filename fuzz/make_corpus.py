#!/usr/bin/env python3
"""Regenerates fuzz/fixtures/ and the seed inputs of fuzz/corpus/<target>/ (docs/FUZZING.md).

Seeds come from the bundled scenes (scenes/), the shared assets (../shared/assets, small files
or down-sampled copies made with oiiotool) and hand-made tiny inputs written here. Fixtures
are the files the harnesses copy into their work folder so that fuzzed scene and glTF inputs
can name them ("tex.png", "env.hdr", "tri.gltf", ...). Needs python3 and oiiotool
(openimageio-tools). Inputs the fuzzer added to a corpus (named by their SHA-1) are kept.
"""
import base64
import json
import os
import re
import shutil
import struct
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
FUZZ = os.path.join(ROOT, "fuzz")
FIXTURES = os.path.join(FUZZ, "fixtures")
CORPUS = os.path.join(FUZZ, "corpus")
ASSETS = os.path.join(os.path.dirname(ROOT), "shared", "assets")


def oiio(*args):
    """oiiotool, with the attributes that change from run to run (the date, the command
    line with its absolute paths) left out, so that regenerating changes nothing."""
    args = list(args)
    at = args.index("-o")
    args[at:at] = ["--attrib", "DateTime", "2000:01:01 00:00:00"]
    subprocess.run(["oiiotool", "--nosoftwareattrib", *args], check=True)


def write(path, data):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    mode = "wb" if isinstance(data, bytes) else "w"
    with open(path, mode) as f:
        f.write(data)


def seed(target, name, data):
    write(os.path.join(CORPUS, target, name), data)


# ---- glTF ---------------------------------------------------------------------------------

def triangle_buffer():
    """Positions, normals, uvs (float), tangents, u16 indices, u8-normalized colours."""
    pos = [0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0]
    nrm = [0, 0, 1] * 4
    uv = [0, 1, 1, 1, 0, 0, 1, 0]
    tan = [1, 0, 0, 1] * 4
    idx = [0, 1, 2, 2, 1, 3]
    b = struct.pack("<12f", *pos) + struct.pack("<12f", *nrm) + struct.pack("<8f", *uv)
    b += struct.pack("<16f", *tan) + struct.pack("<6H", *idx)
    b += struct.pack("<16B", *([255, 128, 0, 255] * 4))
    views = [(0, 48), (48, 48), (96, 32), (128, 64), (192, 12), (204, 16)]
    return b, views


def triangle_gltf(buffer_uri, buffer_len, image=None, extra=None):
    _, views = triangle_buffer()
    g = {
        "asset": {"version": "2.0", "generator": "plumb fuzz/make_corpus.py"},
        "extensionsUsed": ["KHR_lights_punctual", "KHR_texture_transform",
                           "KHR_materials_emissive_strength"],
        "scene": 0,
        "scenes": [{"nodes": [0, 1, 2]}],
        "nodes": [
            {"mesh": 0, "name": "quad", "translation": [0, 0, -1], "rotation": [0, 0, 0, 1],
             "scale": [1, 1, 1], "children": [3]},
            {"camera": 0, "matrix": [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0.5, 0.5, 3, 1]},
            {"extensions": {"KHR_lights_punctual": {"light": 0}}, "translation": [0, 2, 2]},
            {"mesh": 0, "scale": [0.5, 0.5, 0.5], "translation": [2, 0, 0]},
        ],
        "cameras": [{"type": "perspective",
                     "perspective": {"yfov": 0.8, "znear": 0.1, "zfar": 100, "aspectRatio": 1.5}}],
        "extensions": {"KHR_lights_punctual": {"lights": [
            {"type": "point", "color": [1, 1, 1], "intensity": 5},
            {"type": "spot", "intensity": 2, "spot": {"innerConeAngle": 0.2, "outerConeAngle": 0.6}},
            {"type": "directional", "intensity": 1, "range": 3}]}},
        "meshes": [{"name": "quad", "primitives": [{
            "attributes": {"POSITION": 0, "NORMAL": 1, "TEXCOORD_0": 2, "TANGENT": 3, "COLOR_0": 5},
            "indices": 4, "material": 0, "mode": 4}]}],
        "materials": [{
            "name": "textured",
            "pbrMetallicRoughness": {
                "baseColorFactor": [1, 0.8, 0.6, 1], "metallicFactor": 0.2, "roughnessFactor": 0.6,
                "baseColorTexture": {"index": 0, "extensions": {"KHR_texture_transform": {
                    "offset": [0.1, 0.2], "rotation": 0.3, "scale": [2, 2]}}},
                "metallicRoughnessTexture": {"index": 0}},
            "normalTexture": {"index": 0, "scale": 0.8},
            "occlusionTexture": {"index": 0, "strength": 0.5},
            "emissiveTexture": {"index": 0},
            "emissiveFactor": [0.1, 0.1, 0.1],
            "extensions": {"KHR_materials_emissive_strength": {"emissiveStrength": 2}},
            "alphaMode": "MASK", "alphaCutoff": 0.4, "doubleSided": True}],
        "textures": [{"source": 0, "sampler": 0}],
        "samplers": [{"wrapS": 33071, "wrapT": 33648, "magFilter": 9729, "minFilter": 9987}],
        "images": [image or {"uri": "tex.png"}],
        "buffers": [{"byteLength": buffer_len, **({"uri": buffer_uri} if buffer_uri else {})}],
        "bufferViews": [{"buffer": 0, "byteOffset": o, "byteLength": n} for o, n in views],
        "accessors": [
            {"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3",
             "min": [0, 0, 0], "max": [1, 1, 0]},
            {"bufferView": 1, "componentType": 5126, "count": 4, "type": "VEC3"},
            {"bufferView": 2, "componentType": 5126, "count": 4, "type": "VEC2"},
            {"bufferView": 3, "componentType": 5126, "count": 4, "type": "VEC4"},
            {"bufferView": 4, "componentType": 5123, "count": 6, "type": "SCALAR"},
            {"bufferView": 5, "componentType": 5121, "normalized": True, "count": 4,
             "type": "VEC4"},
        ],
    }
    if extra:
        extra(g)
    return g


def glb(gltf_json, bin_chunk):
    j = json.dumps(gltf_json, separators=(",", ":")).encode()
    j += b" " * (-len(j) % 4)
    bin_chunk += b"\0" * (-len(bin_chunk) % 4)
    body = struct.pack("<I", len(j)) + b"JSON" + j
    if bin_chunk:
        body += struct.pack("<I", len(bin_chunk)) + b"BIN\0" + bin_chunk
    return b"glTF" + struct.pack("<II", 2, 12 + len(body)) + body


def data_uri(data, mime="application/octet-stream"):
    return "data:%s;base64,%s" % (mime, base64.b64encode(data).decode())


def dumps(g):
    return json.dumps(g, indent=1)


def gltf_seeds():
    buf, _ = triangle_buffer()
    tex = open(os.path.join(FIXTURES, "tex.png"), "rb").read()
    write(os.path.join(FIXTURES, "tri.bin"), buf)
    write(os.path.join(FIXTURES, "tri.gltf"), dumps(triangle_gltf("tri.bin", len(buf))))
    # .glb: the image in a bufferView after the geometry.
    pad = b"\0" * (-len(buf) % 4)
    glb_bin = buf + pad + tex

    def image_view(g):
        g["bufferViews"].append({"buffer": 0, "byteOffset": len(buf) + len(pad),
                                 "byteLength": len(tex)})
        g["images"] = [{"bufferView": len(g["bufferViews"]) - 1, "mimeType": "image/png"}]
    tri_glb = glb(triangle_gltf(None, len(glb_bin), extra=image_view), glb_bin)
    write(os.path.join(FIXTURES, "tri.glb"), tri_glb)

    # A node beyond the float range (translation 1e39, finite as a double), for scene
    # files that name it with a camera of their own.
    def far(g):
        g["nodes"][3]["translation"] = [1e39, 0, 0]
    write(os.path.join(FIXTURES, "far.gltf"),
          dumps(triangle_gltf(data_uri(buf), len(buf), extra=far)))

    seed("gltf", "tri_external.gltf", dumps(triangle_gltf("tri.bin", len(buf))))
    seed("gltf", "tri.glb", tri_glb)
    seed("gltf", "tri_datauri.gltf", dumps(triangle_gltf(
        data_uri(buf), len(buf), image={"uri": data_uri(tex, "image/png")})))

    def strip(g):  # triangle strip and fan, no indices, no normals/tangents
        p = g["meshes"][0]["primitives"][0]
        g["meshes"][0]["primitives"] = [
            {"attributes": {"POSITION": 0}, "mode": 5},
            {"attributes": {"POSITION": 0, "TEXCOORD_0": 2}, "mode": 6, "material": 0},
            {"attributes": {"POSITION": 0}, "mode": 1},
            dict(p, indices=4, mode=4)]
        del g["scene"], g["scenes"]
    seed("gltf", "strip_fan.gltf", dumps(triangle_gltf(data_uri(buf), len(buf), extra=strip)))

    def sparse(g):  # sparse substitution and byteStride
        g["accessors"].append({"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3",
                               "sparse": {"count": 2, "indices": {"bufferView": 4,
                                                                   "componentType": 5123},
                                          "values": {"bufferView": 1}}})
        g["bufferViews"][2]["byteStride"] = 8
        g["meshes"][0]["primitives"][0]["attributes"]["POSITION"] = 6
    seed("gltf", "sparse.gltf", dumps(triangle_gltf(data_uri(buf), len(buf), extra=sparse)))

    def quantized(g):  # KHR_mesh_quantization: normalized shorts/bytes
        g["extensionsRequired"] = ["KHR_mesh_quantization"]
        g["extensionsUsed"].append("KHR_mesh_quantization")
        g["accessors"][2] = {"bufferView": 5, "componentType": 5121, "normalized": True,
                             "count": 4, "type": "VEC2", "byteOffset": 0}
        g["bufferViews"][5]["byteStride"] = 4
        g["accessors"][4]["componentType"] = 5121
        g["accessors"][4]["count"] = 6
    seed("gltf", "quantized.gltf", dumps(triangle_gltf(data_uri(buf), len(buf), extra=quantized)))

    def hierarchy(g):  # a deeper tree, a skin, animations, an unsupported extension
        g["nodes"] += [{"children": [5], "rotation": [0, 0.7071, 0, 0.7071]},
                       {"mesh": 0, "skin": 0}]
        g["scenes"][0]["nodes"].append(4)
        g["skins"] = [{"joints": [4]}]
        g["extensionsUsed"].append("KHR_materials_clearcoat")
        g["cameras"].append({"type": "orthographic",
                             "orthographic": {"xmag": 1, "ymag": 1, "znear": 0, "zfar": 1}})
        g["nodes"][3]["camera"] = 1
    seed("gltf", "hierarchy.gltf", dumps(triangle_gltf(data_uri(buf), len(buf), extra=hierarchy)))

    minimal = {"asset": {"version": "2.0"}}
    seed("gltf", "minimal.gltf", json.dumps(minimal))
    seed("gltf", "minimal.glb", glb(minimal, b""))

    for rel in ["models/TextureCoordinateTest/TextureCoordinateTest.glb",
                "models/BoxTextured/BoxTextured.glb", "models/OrientationTest/OrientationTest.glb"]:
        p = os.path.join(ASSETS, rel)
        if os.path.exists(p):
            shutil.copy(p, os.path.join(CORPUS, "gltf", os.path.basename(p)))
    # TwoSidedPlane with its buffer inlined and its textures pointed at the fixture.
    p = os.path.join(ASSETS, "models/TwoSidedPlane/TwoSidedPlane.gltf")
    if os.path.exists(p):
        g = json.load(open(p))
        for b in g.get("buffers", []):
            b["uri"] = data_uri(open(os.path.join(os.path.dirname(p), b["uri"]), "rb").read())
        for im in g.get("images", []):
            im["uri"] = "tex.png"
        seed("gltf", "TwoSidedPlane.gltf", dumps(g))
    p = os.path.join(ROOT, "scenes/diagnose/mirrored_floor.gltf")
    if os.path.exists(p):
        g = json.load(open(p))
        for im in g.get("images", []):
            if "uri" in im and not im["uri"].startswith("data:"):
                im["uri"] = "tex.png"
        seed("gltf", "mirrored_floor.gltf", dumps(g))


# ---- Images -------------------------------------------------------------------------------

def image_fixtures():
    os.makedirs(FIXTURES, exist_ok=True)
    f = lambda n: os.path.join(FIXTURES, n)
    oiio("--pattern", "checker:width=2:height=2:color1=1,0.5,0.2,1:color2=0.1,0.2,0.9,0.5",
         "4x4", "4", "-d", "uint8", "-o", f("tex.png"))
    oiio("--pattern", "fill:top=1,0.5,0.2:bottom=0.1,0.2,0.3", "8x8", "3", "-d", "uint8",
         "-o", f("tex.jpg"))
    oiio("--pattern", "fill:top=4,2,1:bottom=0.1,0.2,0.3", "8x4", "3", "-o", f("env.hdr"))
    oiio("--pattern", "fill:top=4,2,1:bottom=0.1,0.2,0.3", "8x4", "3", "-d", "half",
         "-o", f("env.exr"))
    oiio("--pattern", "fill:top=2,1,1:bottom=0.1,0.2,0.3", "4x4", "3", "-d", "half",
         "-o", f("face.exr"))


def image_seeds():
    d = os.path.join(CORPUS, "image")
    os.makedirs(d, exist_ok=True)
    o = lambda n: os.path.join(d, n)
    pat = ["--pattern", "checker:width=2:height=2:color1=1,0.5,0.2,1:color2=0.1,0.2,0.9,0.5"]
    oiio(*pat, "8x8", "4", "-d", "uint8", "-o", o("rgba8.png"))
    oiio(*pat, "8x8", "3", "-d", "uint16", "-o", o("rgb16.png"))
    oiio(*pat, "8x8", "1", "-d", "uint8", "-o", o("grey8.png"))
    oiio(*pat, "8x8", "2", "-d", "uint8", "-o", o("greyalpha8.png"))
    oiio(*pat, "16x8", "3", "-d", "uint8", "-o", o("rgb_2to1.png"))
    oiio(*pat, "8x8", "3", "-d", "uint8", "--compression", "jpeg:60", "-o", o("rgb.jpg"))
    oiio(*pat, "8x8", "1", "-d", "uint8", "-o", o("grey.jpg"))
    oiio(*pat, "16x8", "3", "-o", o("rgb.hdr"))
    oiio(*pat, "16x8", "3", "-d", "half", "--compression", "zip", "-o", o("rgb_half_zip.exr"))
    oiio(*pat, "8x8", "4", "-d", "float", "--compression", "piz", "-o", o("rgba_float_piz.exr"))
    oiio(*pat, "8x8", "3", "-d", "half", "--tile", "4", "4", "-o", o("rgb_tiled.exr"))
    oiio(*pat, "8x8", "3", "-d", "uint8", "-o", o("rgb.tga"))
    oiio(*pat, "8x8", "3", "-d", "uint8", "-o", o("rgb.bmp"))
    oiio(*pat, "8x8", "3", "-d", "uint8", "-o", o("rgb.tif"))
    # Down-sampled copies of the bundled and shared images.
    for src, name, size in [
            (os.path.join(ROOT, "scenes/default/checker.png"), "checker_16.png", "16x16"),
            (os.path.join(ROOT, "scenes/default/bumps.png"), "bumps_16.png", "16x16"),
            (os.path.join(ASSETS, "env/Yokohama/front.jpg"), "yokohama_front_16.jpg", "16x16"),
            (os.path.join(ASSETS, "env/venice_sunset_1k/venice_sunset_1k.hdr"), "venice_32.hdr",
             "32x16"),
            (os.path.join(ASSETS, "models/TwoSidedPlane/TwoSidedPlane_Normal.png"),
             "twosided_normal_16.png", "16x16")]:
        if os.path.exists(src):
            oiio(src, "--resize", size, "-o", o(name))


def exr_seeds():
    d = os.path.join(CORPUS, "exr")
    os.makedirs(d, exist_ok=True)
    o = lambda n: os.path.join(d, n)
    pat = ["--pattern", "noise:type=uniform:min=0:max=1", "8x6"]
    # As `plumb render` writes: beauty, AOV layers, plumb/ metadata
    # (docs/CONVENTIONS.md "Layers both renderers write").
    oiio(*pat, "12", "-d", "float",
         "--chnames", "R,G,B,A,N.X,N.Y,N.Z,uv.U,uv.V,variance.R,variance.G,variance.B",
         "--attrib", "plumb/renderer", "path", "--attrib", "plumb/readsFrontFacing", "false",
         "--compression", "zip", "-o", o("render_layers.exr"))
    oiio(*pat, "4", "-d", "half", "--chnames", "R,G,B,A", "--compression", "piz",
         "-o", o("beauty_half_piz.exr"))
    oiio(*pat, "3", "-d", "float", "--chnames", "brdf.D,brdf.F,brdf.G", "--compression", "rle",
         "-o", o("named_layer_rle.exr"))
    oiio(*pat, "3", "-d", "float", "--compression", "none", "--tile", "4", "4",
         "-o", o("tiled_none.exr"))
    oiio(*pat, "3", "-d", "half", "--compression", "b44", "-o", o("b44.exr"))
    oiio(*pat, "3", "-d", "half", "--compression", "dwaa", "-o", o("dwaa.exr"))
    oiio(*pat, "3", "-d", "half", "--compression", "pxr24", "-o", o("pxr24.exr"))
    oiio(*pat, "1", "-d", "float", "--chnames", "Z", "-o", o("depth.exr"))


# ---- Scene files and bindings -------------------------------------------------------------

def to_fixture(value):
    """A bundled scene's file names, pointed at the work folder's fixtures."""
    if isinstance(value, dict):
        return {k: to_fixture(v) for k, v in value.items()}
    if isinstance(value, list):
        return [to_fixture(v) for v in value]
    if isinstance(value, str):
        for ext, fixture in [(".png", "tex.png"), (".jpg", "tex.jpg"), (".hdr", "env.hdr"),
                             (".exr", "env.exr"), (".gltf", "tri.gltf"), (".glb", "tri.glb")]:
            if value.lower().endswith(ext):
                return fixture
    return value


def scene_seeds():
    for dirpath, _, files in os.walk(os.path.join(ROOT, "scenes")):
        for n in sorted(files):
            if n.endswith(".json"):
                s = to_fixture(json.load(open(os.path.join(dirpath, n))))
                s.pop("description", None)
                # Fewer rings: fast seeds (the harness declines sizes over 256).
                for obj in s.get("objects", []):
                    if "rings" in obj:
                        obj["rings"] = min(obj["rings"], 16)
                seed("scene_file", "bundled_" + n, json.dumps(s))
    hand = {
        "every_key.json": {
            "description": "every key of the scene format",
            "gltf": ["tri.gltf", "tri.glb"],
            "objects": [
                {"shape": "sphere", "name": "s", "center": [0, 1, 0], "scale": [1, 2, 1],
                 "radius": 0.5, "rings": 8,
                 "material": {"name": "m", "baseColor": [1, 0.5, 0.2, 0.9], "metallic": 0.5,
                              "roughness": 0.3, "specularFactor": 0.5, "emissive": [0.1, 0, 0],
                              "emissiveStrength": 2, "normalScale": 0.5,
                              "occlusionStrength": 0.5, "doubleSided": True,
                              "alphaMode": "MASK", "alphaCutoff": 0.3, "wrap": "mirror",
                              "baseColorTexture": "tex.png", "emissiveTexture": "env.hdr",
                              "normalTexture": "tex.png", "metallicRoughnessTexture": "tex.jpg",
                              "occlusionTexture": "env.exr"}},
                {"shape": "plane", "normal": [0, 0, 1], "size": [2, 3], "cells": 2,
                 "uvScale": [2, 2], "material": {"wrap": "clamp", "alphaMode": "BLEND"}}],
            "materialOverride": {"baseColor": [0.5, 0.5, 0.5], "roughness": 0.5},
            "environment": {"cubemap": ["face.exr"] * 6, "intensity": 0.5, "resolution": 2},
            "lights": [
                {"type": "point", "name": "p", "position": [0, 2, 0], "color": [1, 1, 1],
                 "intensity": 3, "range": 10},
                {"type": "directional", "direction": [0, -1, 0]},
                {"type": "spot", "position": [0, 3, 0], "direction": [0, -1, 0],
                 "innerConeAngle": 0.2, "outerConeAngle": 0.5}],
            "image": {"width": 64, "height": 48},
            "profile": "gltf",
            "camera": {"position": [0, 1, 4], "target": [0, 0, 0], "up": [0, 1, 0],
                       "yfovDeg": 50, "znear": 0.1, "zfar": 100}},
        "gltf_camera.json": {"gltf": "tri.gltf", "camera": {"gltfCamera": 0},
                             "environment": {"equirect": "env.hdr", "resolution": 4}},
        "ldr_cubemap.json": {"environment": {"cubemap": ["tex.png"] * 6, "resolution": 8},
                             "objects": [{"shape": "plane"}]},
        "constant_env.json": {"environment": {"constant": [0.2, 0.3, 0.4]}},
        "glb_only.json": {"gltf": "tri.glb", "materialOverride": {"metallic": 0}},
        "empty.json": {},
    }
    for n, s in hand.items():
        seed("scene_file", n, json.dumps(s))
    seed("scene_file", "malformed.json", '{"objects": [{"shape": "sphere",')


def bindings_seeds():
    for n in ["bindings.json", "pbr_bindings.json"]:
        p = os.path.join(ROOT, "examples/course", n)
        if os.path.exists(p):
            shutil.copy(p, os.path.join(CORPUS, "bindings", n))
    seed("bindings", "empty.json", "{}")
    seed("bindings", "all.json", json.dumps({"model": "uModel", "view": "uView",
                                             "lightColors": "lights.color",
                                             "prefilterMap": "uPrefilter"}))
    seed("bindings", "not_string.json", '{"model": 3}')
    seed("bindings", "unknown.json", '{"modle": "m"}')


def dictionaries():
    """JSON keys and enum strings the scene format and glTF use (libFuzzer -dict)."""
    scene = set()
    src = open(os.path.join(ROOT, "src/scene/scene_file.cpp")).read()
    for m in re.finditer(r'r\.(?:has|raw|number|integer|boolean|string|choice|vec3|vec2|file|'
                         r'numbers)\("([A-Za-z]+)"', src):
        scene.add(m.group(1))
    for m in re.finditer(r'\b[a-z]r\.(?:has|raw|number|integer|boolean|string|choice|vec3|vec2|'
                         r'file|numbers)\("([A-Za-z]+)"', src):
        scene.add(m.group(1))
    scene |= {"sphere", "plane", "point", "directional", "spot", "OPAQUE", "MASK", "BLEND",
              "repeat", "clamp", "mirror", "learnopengl", "gltf", "tex.png", "tex.jpg",
              "env.hdr", "env.exr", "face.exr", "tri.gltf", "tri.glb", "far.gltf", "scene.json"}
    gltf = {"asset", "version", "2.0", "scene", "scenes", "nodes", "children", "mesh", "meshes",
            "primitives", "attributes", "POSITION", "NORMAL", "TANGENT", "TEXCOORD_0",
            "TEXCOORD_1", "COLOR_0", "indices", "material", "materials", "mode", "targets",
            "accessors", "bufferView", "bufferViews", "buffer", "buffers", "byteOffset",
            "byteLength", "byteStride", "componentType", "count", "type", "normalized", "min",
            "max", "sparse", "values", "SCALAR", "VEC2", "VEC3", "VEC4", "MAT4", "uri",
            "mimeType", "image/png", "image/jpeg", "images", "textures", "source", "sampler",
            "samplers", "wrapS", "wrapT", "magFilter", "minFilter", "pbrMetallicRoughness",
            "baseColorFactor", "baseColorTexture", "metallicFactor", "roughnessFactor",
            "metallicRoughnessTexture", "normalTexture", "occlusionTexture", "emissiveTexture",
            "emissiveFactor", "alphaMode", "alphaCutoff", "doubleSided", "scale", "strength",
            "index", "texCoord", "matrix", "translation", "rotation", "camera", "cameras",
            "perspective", "orthographic", "yfov", "znear", "zfar", "aspectRatio", "skin",
            "skins", "joints", "animations", "extensions", "extensionsUsed",
            "extensionsRequired", "KHR_lights_punctual", "KHR_materials_emissive_strength",
            "emissiveStrength", "KHR_materials_specular", "specularFactor",
            "KHR_texture_transform", "offset", "KHR_mesh_quantization", "lights", "light",
            "color", "intensity", "range", "spot", "innerConeAngle", "outerConeAngle",
            "point", "directional", "data:application/octet-stream;base64,",
            "data:image/png;base64,", "tex.png", "tri.bin", "5120", "5121", "5122", "5123",
            "5125", "5126", "10497", "33071", "33648", "glTF", "JSON", "BIN\\x00"}
    def dict_text(words):
        out = []
        for w in sorted(words):
            raw = w.isdigit() or w.startswith(("glTF", "JSON", "BIN"))
            out.append('"%s"' % w if raw else '"\\"%s\\""' % w)
        return "\n".join(out) + "\n"
    write(os.path.join(FUZZ, "dict", "scene_file.dict"), dict_text(scene))
    write(os.path.join(FUZZ, "dict", "gltf.dict"), dict_text(gltf))
    contract = re.findall(r'^\s+\{"([A-Za-z]+)", GL_',
                          open(os.path.join(ROOT, "src/raster/shader_contract.cpp")).read(), re.M)
    write(os.path.join(FUZZ, "dict", "bindings.dict"), dict_text(set(contract)))


def main():
    # Seeds are regenerated; files the fuzzer added (40 hex digits) are kept.
    for t in ["scene_file", "gltf", "image", "bindings", "exr"]:
        d = os.path.join(CORPUS, t)
        if os.path.isdir(d):
            for n in os.listdir(d):
                if not re.fullmatch(r"[0-9a-f]{40}", n):
                    os.remove(os.path.join(d, n))
        os.makedirs(d, exist_ok=True)
    image_fixtures()
    gltf_seeds()
    image_seeds()
    exr_seeds()
    scene_seeds()
    bindings_seeds()
    dictionaries()


if __name__ == "__main__":
    sys.exit(main())
