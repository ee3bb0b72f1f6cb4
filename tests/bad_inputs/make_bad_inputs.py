#!/usr/bin/env python3
"""Writes plumb's bad-input cases (issue 11; docs/VERDICTS.md "Verdicts fail closed").

    make_bad_inputs.py OUT_DIR [--category NAME]...

Each case is a folder OUT_DIR/<category>/<id>/ holding the malformed input and whatever it
needs, and an entry of OUT_DIR/<category>/manifest.json:

    {"id": ..., "args": [plumb's arguments, run with the case folder as the working
     directory], "exit": the expected exit code, "fragment": a piece of the expected
     one-line message, "names": the file the message must name, "outputs": paths that must
     not exist afterwards, "timeout": seconds, "control": true for a case that must succeed
     (it proves the harness and the fixtures right; it is not a malformed input),
     "pending": who is fixing it, when a case is known to fail today}

tests/bad_input_test.cpp runs every case through the real plumb binary: the exit code, one
line on stderr naming the file with the fragment, and no file left in the case folder.

Only the Python standard library is used: the PNG, JPEG, Radiance HDR, OpenEXR, glTF and
GLB files are written here from their specifications (cited at each writer), so that every
byte of a malformed file is deliberate.
"""

import argparse
import base64
import json
import math
import os
import shutil
import struct
import sys
import zlib

# ---- File writers --------------------------------------------------------------------


def png_chunk(kind, data):
    # PNG (ISO/IEC 15948) section 5.3: length, type, data, CRC-32 of type and data.
    return (struct.pack(">I", len(data)) + kind + data +
            struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF))


PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


def png(width, height, pixels=None, colour_type=2, ihdr_size=None, idat=None):
    """An 8-bit PNG; `pixels` is bytes, row-major, as many channels as colour_type has
    (0 grey, 2 RGB, 6 RGBA). `ihdr_size` overrides the size the header claims; `idat`
    overrides the compressed data."""
    channels = {0: 1, 2: 3, 4: 2, 6: 4}[colour_type]
    if idat is None:
        if pixels is None:
            pixels = bytes((x * 37 + y * 91) % 256 for y in range(height)
                           for x in range(width * channels))
        stride = width * channels
        raw = b"".join(b"\x00" + pixels[y * stride:(y + 1) * stride] for y in range(height))
        idat = zlib.compress(raw)
    w, h = ihdr_size or (width, height)
    ihdr = struct.pack(">IIBBBBB", w, h, 8, colour_type, 0, 0, 0)
    return (PNG_SIGNATURE + png_chunk(b"IHDR", ihdr) + png_chunk(b"IDAT", idat) +
            png_chunk(b"IEND", b""))


def png_zeros(width, height):
    """A grey PNG of zeros, compressed row by row (a 16k x 16k one is ~260 KB)."""
    c = zlib.compressobj(9)
    row = b"\x00" * (width + 1)
    idat = b"".join(c.compress(row) for _ in range(height)) + c.flush()
    return png(width, height, colour_type=0, idat=idat)


def jpeg(width, height, claim=None, cut=None):
    """A baseline greyscale JPEG (ITU-T T.81) of mid grey: one quantisation table, and
    Huffman tables of one code each (DC category 0, AC end-of-block), so every 8x8 block
    is the two bits "00". `claim` overrides the size SOF0 says; `cut` keeps that many
    bytes."""
    def segment(marker, payload):
        return b"\xff" + bytes([marker]) + struct.pack(">H", len(payload) + 2) + payload

    w, h = claim or (width, height)
    dqt = segment(0xDB, b"\x00" + b"\x01" * 64)
    sof = segment(0xC0, struct.pack(">BHHB", 8, h, w, 1) + b"\x01\x11\x00")
    one_code = bytes([1] + [0] * 15) + b"\x00"
    dht = segment(0xC4, b"\x00" + one_code) + segment(0xC4, b"\x10" + one_code)
    sos = segment(0xDA, b"\x01\x01\x00\x00\x3f\x00")
    blocks = math.ceil(width / 8) * math.ceil(height / 8)
    bits = "00" * blocks
    bits += "1" * (-len(bits) % 8)
    data = bytes(int(bits[i:i + 8], 2) for i in range(0, len(bits), 8))
    data = data.replace(b"\xff", b"\xff\x00")  # T.81 F.1.2.3 byte stuffing
    out = b"\xff\xd8" + dqt + sof + dht + sos + data + b"\xff\xd9"
    return out[:cut] if cut is not None else out


def hdr(width, height, rgb=None, header_size=None, cut=None):
    """A Radiance RGBE file, flat (uncompressed) scanlines. `rgb` is a list of (r, g, b)
    floats, row-major."""
    def rgbe(r, g, b):
        m = max(r, g, b)
        if m < 1e-32:
            return b"\x00\x00\x00\x00"
        mant, exp = math.frexp(m)
        scale = mant * 256.0 / m
        return bytes([int(r * scale), int(g * scale), int(b * scale), exp + 128])

    if rgb is None:
        rgb = [(0.5, 0.25, 1.0)] * (width * height)
    w, h = header_size or (width, height)
    head = b"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n" + f"-Y {h} +X {w}\n".encode()
    out = head + b"".join(rgbe(*p) for p in rgb)
    return out[:cut] if cut is not None else out


def exr(width, height, channels, data_window=None, cut=None):
    """A scanline OpenEXR file, no compression, FLOAT channels (OpenEXR file layout:
    magic, version, header attributes, line offset table, one scanline per chunk).
    `channels` maps a name to its row-major values; `data_window` overrides the size the
    header claims (then no pixel data is written)."""
    def attribute(name, kind, value):
        return name.encode() + b"\0" + kind.encode() + b"\0" + struct.pack("<i", len(value)) + value

    names = sorted(channels)  # channels are stored in alphabetical order
    # Per channel: name, pixel type 2 (FLOAT), pLinear, 3 reserved bytes, x and y sampling.
    chlist = b"".join(n.encode() + b"\0" + struct.pack("<iB3xii", 2, 0, 1, 1) for n in names)
    chlist += b"\0"
    w, h = data_window or (width, height)
    box = struct.pack("<iiii", 0, 0, w - 1, h - 1)
    header = (struct.pack("<ii", 20000630, 2) +
              attribute("channels", "chlist", chlist) +
              attribute("compression", "compression", b"\x00") +
              attribute("dataWindow", "box2i", box) +
              attribute("displayWindow", "box2i", box) +
              attribute("lineOrder", "lineOrder", b"\x00") +
              attribute("pixelAspectRatio", "float", struct.pack("<f", 1.0)) +
              attribute("screenWindowCenter", "v2f", struct.pack("<ff", 0, 0)) +
              attribute("screenWindowWidth", "float", struct.pack("<f", 1.0)) + b"\0")
    if data_window:
        # A header that claims a size no data follows: a whole line offset table (OpenEXR
        # reads it on open), each offset pointing at where its line would be.
        line = 8 + 4 * w * len(names)
        first = len(header) + 8 * h
        out = header + b"".join(struct.pack("<Q", first + y * line) for y in range(h))
        return out[:cut] if cut is not None else out
    line_bytes = 4 * width * len(names)
    table_start = len(header)
    first = table_start + 8 * height
    offsets = b"".join(struct.pack("<Q", first + y * (8 + line_bytes)) for y in range(height))
    lines = b""
    for y in range(height):
        row = b"".join(struct.pack(f"<{width}f", *channels[n][y * width:(y + 1) * width])
                       for n in names)
        lines += struct.pack("<ii", y, len(row)) + row
    out = header + offsets + lines
    return out[:cut] if cut is not None else out


def exr_rgb(width, height, value=(0.5, 0.5, 0.5), bad=None):
    """An RGB EXR of one colour; `bad` = (x, y, channel, value) plants one texel."""
    ch = {c: [value[i]] * (width * height) for i, c in enumerate("RGB")}
    if bad:
        x, y, c, v = bad
        ch["RGB"[c]][y * width + x] = v
    return exr(width, height, ch)


def glb(document, binary=b""):
    """A binary glTF (glTF 2.0 "Binary glTF Layout"): a 12-byte header, a JSON chunk and a
    BIN chunk, each padded to 4 bytes."""
    text = json.dumps(document).encode()
    text += b" " * (-len(text) % 4)
    binary += b"\0" * (-len(binary) % 4)
    chunks = struct.pack("<I4s", len(text), b"JSON") + text
    if binary:
        chunks += struct.pack("<I4s", len(binary), b"BIN\0") + binary
    return struct.pack("<4sII", b"glTF", 2, 12 + len(chunks)) + chunks


def triangle(positions=None, indices=None):
    """A one-triangle glTF document and its buffer bytes (positions VEC3 float, then
    UNSIGNED_SHORT indices)."""
    positions = positions or [(0, 0, 0), (1, 0, 0), (0, 1, 0)]
    indices = indices or [0, 1, 2]
    pos = b"".join(struct.pack("<3f", *p) for p in positions)
    idx = struct.pack(f"<{len(indices)}H", *indices)
    idx += b"\0" * (-len(idx) % 4)
    finite = [p for p in positions if all(math.isfinite(c) for c in p)] or [(0, 0, 0)]
    lo = [min(p[i] for p in finite) for i in range(3)]
    hi = [max(p[i] for p in finite) for i in range(3)]
    doc = {
        "asset": {"version": "2.0"},
        "scene": 0,
        "scenes": [{"nodes": [0]}],
        "nodes": [{"mesh": 0}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}],
        "accessors": [
            {"bufferView": 0, "componentType": 5126, "count": len(positions), "type": "VEC3",
             "min": lo, "max": hi},
            {"bufferView": 1, "componentType": 5123, "count": len(indices), "type": "SCALAR"},
        ],
        "bufferViews": [
            {"buffer": 0, "byteOffset": 0, "byteLength": len(pos)},
            {"buffer": 0, "byteOffset": len(pos), "byteLength": 2 * len(indices)},
        ],
        "buffers": [{"byteLength": len(pos) + len(idx)}],
    }
    return doc, pos + idx


def data_uri(data, mime="application/octet-stream"):
    return f"data:{mime};base64," + base64.b64encode(data).decode()


def with_texture(doc, image):
    """Gives the triangle a material whose baseColorTexture is `image` (a glTF image
    object) and UVs for it."""
    doc = json.loads(json.dumps(doc))
    doc["images"] = [image]
    doc["textures"] = [{"source": 0}]
    doc["materials"] = [{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}}]
    doc["meshes"][0]["primitives"][0]["material"] = 0
    return doc


# Shaders under plumb's contract (docs/CONTRACT.md "Shader contract"): the smallest valid pair.
VERT = """#version 330 core
layout (location = 0) in vec3 aPos;
uniform mat4 projection;
uniform mat4 view;
uniform mat4 model;
void main() { gl_Position = projection * view * model * vec4(aPos, 1.0); }
"""
FRAG = """#version 330 core
out vec4 FragColor;
void main() { FragColor = vec4(0.5, 0.5, 0.5, 1.0); }
"""

# The budget the bomb cases name, so that they hold on a machine of any memory size.
LIMIT = ["--memory-limit", "8G"]

# A scene every case can start from: one sphere, a constant environment, a tiny image.
SCENE = {"objects": [{"shape": "sphere"}], "environment": {"constant": [1, 1, 1]},
         "image": {"width": 8, "height": 8}}

# ---- Cases ---------------------------------------------------------------------------


class Category:
    def __init__(self, root, name):
        self.name = name
        self.root = os.path.join(root, name)
        if os.path.isdir(self.root):
            shutil.rmtree(self.root)
        os.makedirs(self.root)
        self.cases = []

    def folder(self, case_id):
        d = os.path.join(self.root, case_id)
        os.makedirs(d)
        return d

    def write(self, case_id, name, content):
        path = os.path.join(self.root, case_id, name)
        os.makedirs(os.path.dirname(path), exist_ok=True)
        if isinstance(content, (dict, list)):
            content = json.dumps(content, indent=1)
        if isinstance(content, str):
            content = content.encode()
        with open(path, "wb") as f:
            f.write(content)
        return name

    def case(self, case_id, files, args, fragment, names, exit=2, outputs=(), timeout=60,
             fifo=(), folders=(), links=(), control=False, pending=None):
        """`files` maps a name to its content (bytes, str, or a JSON value); `fifo`,
        `folders` and `links` ((name, target) pairs) make special entries."""
        assert all(c.isalnum() or c in "-_" for c in case_id), case_id
        self.folder(case_id)
        for name, content in files.items():
            self.write(case_id, name, content)
        for name in folders:
            os.makedirs(os.path.join(self.root, case_id, name))
        for name in fifo:
            os.mkfifo(os.path.join(self.root, case_id, name))
        for name, target in links:
            os.symlink(target, os.path.join(self.root, case_id, name))
        entry = {"id": case_id, "args": list(args), "exit": exit, "fragment": fragment,
                 "names": names, "outputs": list(outputs), "timeout": timeout}
        if control:
            entry["control"] = True
        if pending:
            entry["pending"] = pending
        self.cases.append(entry)

    def save(self):
        with open(os.path.join(self.root, "manifest.json"), "w") as f:
            json.dump({"category": self.name, "cases": self.cases}, f, indent=1)


def scene_with(**changes):
    s = json.loads(json.dumps(SCENE))
    s.update(changes)
    return s


def textured(texture, key="baseColorTexture"):
    return scene_with(objects=[{"shape": "plane", "cells": 1, "material": {key: texture}}])


def info(scene="scene.json"):
    return ["info", scene]


def scene_cases(c):
    def bad(case_id, text, fragment, names="scene.json", args=None, **kw):
        c.case(case_id, {"scene.json": text}, args or info(), fragment, names, **kw)

    c.case("control_good_scene", {"scene.json": SCENE}, info(), "", "scene.json", exit=0,
           control=True)
    bad("trailing_comma", '{"objects": [{"shape": "sphere",}]}', "malformed JSON at line 1")
    bad("truncated", '{"objects": [{"shape": "sphere"', "malformed JSON")
    bad("empty_file", "", "malformed JSON")
    bad("not_utf8", b'{"description": "\xff\xfe"}', "malformed JSON")
    bad("not_an_object", "[1, 2, 3]", "must be an object")
    bad("deep_nesting", "[" * 100000 + "]" * 100000, "must be an object")
    bad("duplicate_top_key", '{"image": {"width": 8}, "image": {"width": 16}}',
        "duplicate key 'image'")
    bad("duplicate_nested_key",
        '{"objects": [{"shape": "sphere"}, {"shape": "sphere", "material": '
        '{"roughness": 0.2, "metallic": 0, "roughness": 0.9}}]}',
        "duplicate key 'objects[1].material.roughness'")
    bad("overflow_1e400", '{"camera": {"position": [0, 0, 1e400]}}',
        "'camera.position[2]') does not fit a double")
    bad("overflow_negative", '{"lights": [{"intensity": -1e999}]}',
        "(at 'lights[0].intensity') does not fit a double")
    bad("float_overflow", '{"objects": [{"shape": "sphere", "radius": 1e39}]}',
        "'objects[0].radius' is 1e+39")
    bad("float_overflow_vector", '{"objects": [{"shape": "sphere", "center": [1e39, 0, 0]}]}',
        "'objects[0].center' holds 1e+39")
    bad("integer_too_big", '{"objects": [{"shape": "sphere", "rings": 99999999999999999999}]}',
        "'objects[0].rings' must be an integer")
    bad("znear_above_zfar", '{"camera": {"znear": 10, "zfar": 1}}', "not below 'zfar'")
    bad("znear_equals_zfar", '{"camera": {"znear": 1, "zfar": 1}}', "not below 'zfar'")
    bad("znear_zero", '{"camera": {"znear": 0}}', "'camera.znear' is 0")
    bad("znear_negative", '{"camera": {"znear": -1}}', "in front of the camera")
    bad("zfar_negative", '{"camera": {"zfar": -5}}', "'camera.zfar' is -5")
    bad("camera_overflow", '{"camera": {"position": [3e38, 0, 0], "target": [-3e38, 0, 0]}}',
        "overflows a float")
    bad("camera_up_overflow",
        '{"camera": {"position": [0, 0, 3e38], "target": [0, 3e38, 0], "up": [3e38, 0, 0]}}',
        "not finite")
    bad("light_overflow", '{"lights": [{"color": [3e38, 1, 1], "intensity": 1e10}]}',
        "'lights[0].intensity' times 'color'")
    bad("emissive_overflow",
        '{"objects": [{"shape": "sphere", "material": {"emissive": [3e38, 0, 0], '
        '"emissiveStrength": 1e5}}]}', "'objects[0].material.emissiveStrength' times")
    bad("scale_no_inverse", '{"objects": [{"shape": "sphere", "scale": [1e-39, 1, 1]}]}',
        "normal matrix is not finite")
    bad("size_overflow", '{"objects": [{"shape": "sphere", "radius": 3e38, "scale": [10, 1, 1]}]}',
        "beyond the float range")
    bad("unknown_key", '{"objetcs": []}', "unknown key 'objetcs'")
    bad("wrong_type", '{"objects": [{"shape": "sphere", "radius": "big"}]}', "must be a number")
    bad("rings_over_budget", '{"objects": [{"shape": "sphere", "rings": 4096}]}',
        "'objects[0].rings' is 4096: the mesh needs",
        args=["--memory-limit", "256M"] + info())
    bad("cells_over_budget", '{"objects": [{"shape": "plane", "cells": 4096}]}',
        "'objects[0].cells' is 4096: the mesh needs",
        args=["--memory-limit", "256M"] + info())
    c.case("scene_is_folder", {}, info("scene.json"), "is a folder", "scene.json",
           folders=["scene.json"])
    c.case("scene_is_fifo", {}, info("scene.json"), "not a regular file (a FIFO)", "scene.json",
           fifo=["scene.json"], timeout=20)
    c.case("scene_is_dev_zero", {}, info("/dev/zero"), "not a regular file", "/dev/zero",
           timeout=20)
    c.case("scene_missing", {}, info("nope.json"), "file not found", "nope.json")
    c.case("scene_symlink_to_folder", {}, info("scene.json"), "is a folder", "scene.json",
           folders=["dir"], links=[("scene.json", "dir")])
    c.case("gltf_key_is_fifo", {"scene.json": scene_with(gltf="model.gltf")}, info(),
           "not a regular file (a FIFO)", "model.gltf", fifo=["model.gltf"], timeout=20)
    c.case("crop_outside", {"scene.json": SCENE},
           ["render", "scene.json", "-o", "out.exr", "--crop", "0,0,9,4", "--spp", "1"],
           "--crop 0,0,9,4 is outside the 8x8 image", "", outputs=["out.exr"])
    c.case("crop_negative", {"scene.json": SCENE},
           ["render", "scene.json", "-o", "out.exr", "--crop", "-1,0,4,4", "--spp", "1"],
           "is outside the 8x8 image", "", outputs=["out.exr"])
    c.case("crop_malformed", {"scene.json": SCENE},
           ["render", "scene.json", "-o", "out.exr", "--crop", "4,4,2,2", "--spp", "1"],
           "--crop must be x0,y0,x1,y1", "", outputs=["out.exr"])


def gltf_cases(c):
    doc, buf = triangle()
    good = dict(doc)
    good["buffers"] = [{"byteLength": len(buf), "uri": data_uri(buf)}]

    def gltf(case_id, document, fragment, extra=None, args_prefix=(), **kw):
        files = {"model.gltf": document}
        files.update(extra or {})
        c.case(case_id, files, list(args_prefix) + info("model.gltf"), fragment, "model.gltf",
               **kw)

    def glb_case(case_id, data, fragment, **kw):
        c.case(case_id, {"model.glb": data}, info("model.glb"), fragment, "model.glb", **kw)

    def modified(f):
        d = json.loads(json.dumps(good))
        f(d)
        return d

    c.case("control_good_gltf", {"model.gltf": good}, info("model.gltf"), "", "model.gltf",
           exit=0, control=True)
    c.case("control_good_glb", {"model.glb": glb(doc, buf)}, info("model.glb"), "", "model.glb",
           exit=0, control=True)
    gltf("malformed_json", '{"asset": {"version": "2.0"}, ', "cannot parse glTF")
    gltf("truncated_gltf", json.dumps(good)[:200], "cannot parse glTF")
    gltf("no_asset", modified(lambda d: d.pop("asset")), "cannot parse glTF")
    gltf("accessor_missing", modified(
        lambda d: d["meshes"][0]["primitives"][0]["attributes"].update(POSITION=7)),
        "accessor 7 does not exist")
    gltf("accessor_count_past_buffer", modified(
        lambda d: d["accessors"][0].update(count=1000)), "accessor 0")
    gltf("accessor_bad_component", modified(
        lambda d: d["accessors"][0].update(componentType=5124)), "accessor 0")
    gltf("bufferview_missing", modified(lambda d: d["accessors"][0].update(bufferView=9)),
         "bufferView 9")
    gltf("buffer_too_short", modified(lambda d: d["buffers"][0].update(byteLength=4000)),
         "cannot parse glTF: Failed to decode 'uri'")
    d2, b2 = triangle(indices=[0, 1, 99])
    d2["buffers"] = [{"byteLength": len(b2), "uri": data_uri(b2)}]
    gltf("index_out_of_range", d2, "99")
    d3, b3 = triangle(positions=[(0, 0, 0), (float("nan"), 0, 0), (0, 1, 0)])
    d3["buffers"] = [{"byteLength": len(b3), "uri": data_uri(b3)}]
    gltf("nan_position", d3, "POSITION has a non-finite value at vertex 1")
    d4, b4 = triangle(positions=[(0, 0, 0), (float("inf"), 0, 0), (0, 1, 0)])
    d4["buffers"] = [{"byteLength": len(b4), "uri": data_uri(b4)}]
    gltf("inf_position", d4, "POSITION has a non-finite value at vertex 1")
    gltf("buffer_file_missing", modified(lambda d: d["buffers"][0].update(uri="missing.bin")),
         "missing.bin")
    gltf("buffer_is_fifo", modified(lambda d: d["buffers"][0].update(uri="data.bin")),
         "not a regular file", fifo=["data.bin"], timeout=20)
    gltf("buffer_is_folder", modified(lambda d: d["buffers"][0].update(uri="data.bin")),
         "is a folder", folders=["data.bin"])
    gltf("texture_missing", with_texture(good, {"uri": "tex.png"}), "'tex.png' not found")
    gltf("texture_is_fifo", with_texture(good, {"uri": "tex.png"}), "not a regular file",
         fifo=["tex.png"], timeout=20)
    gltf("texture_is_folder", with_texture(good, {"uri": "tex.png"}), "is a folder",
         folders=["tex.png"])
    gltf("texture_index_missing", modified(
        lambda d: d.update(materials=[{"pbrMetallicRoughness": {"baseColorTexture": {"index": 3}}}])
        or d["meshes"][0]["primitives"][0].update(material=0)), "texture 3 does not exist")
    gltf("texture_truncated_png", with_texture(good, {"uri": "tex.png"}),
         "image 0: tex.png: cannot decode image",
         extra={"tex.png": png(16, 16)[:60]})
    gltf("embedded_png_bomb", with_texture(good, {"uri": data_uri(
        png(1, 1, ihdr_size=(65535, 65535)), "image/png")}), "65535x65535", args_prefix=LIMIT)
    gltf("embedded_not_an_image",
         with_texture(good, {"uri": data_uri(b"not an image", "image/png")}),
         "image 0")
    gltf("required_extension",
         modified(lambda d: d.update(extensionsRequired=["KHR_draco_mesh_compression"])),
         "requires extension KHR_draco_mesh_compression")
    gltf("empty_gltf", "", "empty file")
    c.case("gltf_is_fifo", {}, info("model.gltf"), "not a regular file (a FIFO)", "model.gltf",
           fifo=["model.gltf"], timeout=20)
    glb_case("glb_truncated", glb(doc, buf)[:40], "truncated .glb")
    glb_case("glb_header_only", b"glTF\x02\x00", "the header alone needs 12")
    glb_case("glb_wrong_magic", b"glTX" + glb(doc, buf)[4:], "not a binary glTF")
    glb_case("glb_version_1", glb(doc, buf)[:4] + struct.pack("<I", 1) + glb(doc, buf)[8:],
             "only 2 is supported")
    glb_case("glb_bad_chunk_length",
             glb(doc, buf)[:12] + struct.pack("<I", 99999) + glb(doc, buf)[16:],
             "cannot parse glTF")
    glb_case("glb_missing_bin", glb(doc), "GLB with empty BIN chunk")


def image_cases(c):
    def tex(case_id, name, data, fragment, args_prefix=(), **kw):
        files = {"scene.json": textured(name)}
        if data is not None:
            files[name] = data
        c.case(case_id, files, list(args_prefix) + info(), fragment, name, **kw)

    c.case("control_good_png", {"scene.json": textured("tex.png"), "tex.png": png(4, 4)},
           info(), "", "tex.png", exit=0, control=True)
    c.case("control_good_jpeg", {"scene.json": textured("tex.jpg"), "tex.jpg": jpeg(16, 16)},
           info(), "", "tex.jpg", exit=0, control=True)
    c.case("control_good_hdr", {"scene.json": textured("tex.hdr"), "tex.hdr": hdr(4, 4)},
           info(), "", "tex.hdr", exit=0, control=True)
    c.case("control_good_exr", {"scene.json": textured("tex.exr"), "tex.exr": exr_rgb(4, 4)},
           info(), "", "tex.exr", exit=0, control=True)
    full = png(16, 16)
    tex("png_truncated_idat", "tex.png", full[:len(full) - 30], "cannot decode image")
    tex("png_signature_only", "tex.png", PNG_SIGNATURE, "cannot read image")
    tex("png_zero_bytes", "tex.png", b"", "cannot read image")
    tex("png_bad_crc", "tex.png", full[:29] + b"\0\0\0\0" + full[33:], "IHDR: CRC error")
    tex("png_zero_size", "tex.png", png(1, 1, ihdr_size=(0, 0)), "Invalid IHDR data")
    # The one bomb held to the default budget, half the physical memory: 64 GiB is over it
    # on any machine with less than 128 GiB. The others name a budget, to hold anywhere.
    tex("png_bomb_65535", "tex.png", png(1, 1, colour_type=6, ihdr_size=(65535, 65535)),
        "image 65535x65535 x 4 channels, decoded as float, needs 64 GiB, over the memory "
        "budget of")
    tex("png_bomb_16k_compressible", "tex.png", png_zeros(16384, 16384),
        "image 16384x16384 x 1 channels, decoded as float, needs 1.0 GiB",
        args_prefix=["--memory-limit", "512M"])
    tex("png_bomb_memory_limit", "tex.png", png(64, 64), "over the memory budget of 16 KiB",
        args_prefix=["--memory-limit", "16K"])
    tex("not_an_image", "tex.png", "this is text, not a PNG\n", "cannot read image")
    tex("unknown_extension", "tex.xyz", b"\x00\x01\x02\x03" * 8, "cannot read image")
    tex("jpeg_soi_only", "tex.jpg", b"\xff\xd8", "Premature end of JPEG file")
    tex("jpeg_cut_in_header", "tex.jpg", jpeg(16, 16, cut=30), "Premature end of JPEG file")
    tex("jpeg_bomb", "tex.jpg", jpeg(16, 16, claim=(65500, 65500)),
        "image 65500x65500 x 1 channels", args_prefix=LIMIT)
    tex("jpeg_garbage", "tex.jpg", b"\xff\xd8\xff\xe0" + b"\x00" * 64, "cannot read image")
    tex("hdr_truncated", "tex.hdr", hdr(64, 32, cut=200), "cannot decode image")
    tex("hdr_bad_header", "tex.hdr", b"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\nnonsense\n",
        "missing image size")
    tex("hdr_bomb", "tex.hdr", hdr(1, 1, header_size=(60000, 60000)),
        "image 60000x60000 x 3 channels", args_prefix=LIMIT)
    tex("exr_truncated", "tex.exr", exr_rgb(16, 16)[:300], "Unexpected end of file")
    tex("exr_header_only", "tex.exr", exr_rgb(16, 16)[:40], "cannot read image")
    tex("exr_bomb", "tex.exr",
        exr(1, 1, {"R": [0], "G": [0], "B": [0]}, data_window=(100000, 100000)),
        "image 100000x100000 x 3 channels", args_prefix=LIMIT)
    tex("texture_missing", "tex.png", None, "does not exist")
    tex("texture_is_folder", "tex.png", None, "which is a folder", folders=["tex.png"])
    tex("texture_is_fifo", "tex.png", None, "not a regular file (a FIFO)", fifo=["tex.png"],
        timeout=20)
    c.case("texture_is_dev_zero", {"scene.json": textured("/dev/zero")}, info(),
           "not a regular file (a character device)", "/dev/zero", timeout=20)
    tex("normal_texture_bomb", "n.png", png(1, 1, ihdr_size=(40000, 40000), colour_type=6),
        "image 40000x40000 x 4 channels", args_prefix=LIMIT)


def env_cases(c):
    faces6 = [f"f{i}.exr" for i in range(6)]

    def cube(case_id, faces, fragment, names, scene_extra=None, args_prefix=(), **kw):
        env = {"cubemap": list(faces6)}
        env.update(scene_extra or {})
        files = {"scene.json": scene_with(environment=env)}
        files.update(faces)
        c.case(case_id, files, list(args_prefix) + info(), fragment, names, **kw)

    def equirect(case_id, name, data, fragment, scene_extra=None, args_prefix=(), **kw):
        env = {"equirect": name}
        env.update(scene_extra or {})
        files = {"scene.json": scene_with(environment=env)}
        if data is not None:
            files[name] = data
        c.case(case_id, files, list(args_prefix) + info(), fragment, name, **kw)

    good_faces = {n: exr_rgb(4, 4) for n in faces6}
    cube("control_good_cube", good_faces, "", "scene.json", exit=0, control=True)
    equirect("control_good_equirect", "env.exr", exr_rgb(8, 4), "", exit=0, control=True)
    nan_faces = dict(good_faces, **{"f2.exr": exr_rgb(4, 4, bad=(1, 2, 1, float("nan")))})
    cube("control_clamp_nan_face", nan_faces, "", "scene.json", scene_extra={"clamp": True},
         exit=0, control=True)
    cube("face_sizes_differ", dict(good_faces, **{"f3.exr": exr_rgb(8, 8)}),
         "cube face is 8x8 but the first face", "f3.exr")
    cube("face_not_square", dict(good_faces, **{"f0.exr": exr_rgb(4, 2)}), "not square", "f0.exr")
    cube("face_nan", nan_faces,
         "1 texel is NaN, Inf or negative (the first at x 1, y 2, channel G: nan)", "f2.exr")
    cube("face_inf", dict(good_faces, **{"f5.exr": exr_rgb(4, 4, bad=(3, 3, 0, float("inf")))}),
         "(the first at x 3, y 3, channel R: inf)", "f5.exr")
    cube("face_negative", dict(good_faces, **{"f1.exr": exr_rgb(4, 4, bad=(0, 0, 2, -0.25))}),
         "channel B: -0.25", "f1.exr")
    many = {c: [float("nan")] * 16 for c in "RGB"}
    cube("face_all_nan", dict(good_faces, **{"f4.exr": exr(4, 4, many)}),
         "16 texels are NaN, Inf or negative", "f4.exr")
    cube("face_five_channels", dict(good_faces, **{"f0.exr": exr(4, 4, {
        k: [0.5] * 16 for k in ("R", "G", "B", "A", "Z")})}), "has 5 channels", "f0.exr")
    cube("face_missing", {n: v for n, v in good_faces.items() if n != "f4.exr"},
         "does not exist", "f4.exr")
    cube("face_is_fifo", {n: v for n, v in good_faces.items() if n != "f1.exr"},
         "not a regular file (a FIFO)", "f1.exr", fifo=["f1.exr"], timeout=20)
    mixed = {f"f{i}.png": png(4, 4) for i in range(6) if i != 3}
    mixed["f3.exr"] = exr_rgb(4, 4)
    cube("face_mixed_kinds", mixed, "must be of one kind", "f3.exr",
         scene_extra={"cubemap": ["f0.png", "f1.png", "f2.png", "f3.exr", "f4.png", "f5.png"]})
    cube("five_faces", good_faces, "must list 6 files", "scene.json",
         scene_extra={"cubemap": faces6[:5]})
    cube("face_bomb", dict(good_faces, **{"f0.exr": exr(1, 1, {"R": [0], "G": [0], "B": [0]},
                                                       data_window=(70000, 70000))}),
         "image 70000x70000 x 3 channels", "f0.exr", args_prefix=LIMIT)
    cube("resolution_over_budget", good_faces,
         "'environment.resolution' is 16384: the cube map", "scene.json",
         scene_extra={"resolution": 16384}, args_prefix=["--memory-limit", "1G"])
    equirect("equirect_nan", "env.exr", exr_rgb(8, 4, bad=(5, 1, 0, float("nan"))),
             "(the first at x 5, y 1, channel R: nan)")
    equirect("equirect_negative_inf", "env.exr", exr_rgb(8, 4, bad=(0, 3, 1, float("-inf"))),
             "channel G: -inf")
    equirect("equirect_not_2_to_1", "env.exr", exr_rgb(8, 8), "must be 2:1")
    equirect("equirect_png", "env.png", png(8, 4), "must be a float .hdr or .exr")
    equirect("equirect_truncated_hdr", "env.hdr", hdr(64, 32, cut=120), "cannot decode image")
    equirect("equirect_is_dev_zero", "/dev/zero", None, "not a regular file", timeout=20)
    equirect("equirect_is_folder", "env.exr", None, "is a folder", folders=["env.exr"])
    equirect("equirect_bomb", "env.hdr", hdr(1, 1, header_size=(65000, 32500)),
             "image 65000x32500 x 3 channels", args_prefix=LIMIT)
    c.case("clamp_on_constant",
           {"scene.json": scene_with(environment={"constant": [1, 1, 1], "clamp": True})},
           info(), "'environment.clamp' applies to image environments", "scene.json")


def glsl_cases(c):
    def program(case_id, vert, frag, fragment, names, exit=2, **kw):
        c.case(case_id, {"scene.json": SCENE, "p.vert": vert, "p.frag": frag},
               ["raster", "scene.json", "-o", "out.exr", "--vert", "p.vert", "--frag", "p.frag",
                "--ssaa", "1"], fragment, names, exit=exit, outputs=["out.exr"], **kw)

    program("control_good_program", VERT, FRAG, "", "p.frag", exit=0, control=True)
    program("frag_syntax_error", VERT, FRAG.replace("vec4(0.5", "vec4(0.5 +"), "does not compile",
            "p.frag")
    program("vert_syntax_error", VERT.replace("gl_Position =", "gl_Position"),
            FRAG, "does not compile", "p.vert")
    program("frag_empty", VERT, "", "does not compile", "p.frag")
    program("frag_no_version", VERT, FRAG.replace("#version 330 core\n", ""), "#version", "p.frag")
    program("frag_no_output", VERT, "#version 330 core\nvoid main() {}\n", "output", "p.frag")
    program("frag_endless_loop", VERT,
            FRAG.replace("void main() {", "uniform float roughness;\nvoid main() {\n"
                         "    float x = 0.0;\n    while (roughness >= 0.0) { x += 1.0; }\n"),
            "finish", "p.frag", exit=1, timeout=120)
    program("frag_undeclared", VERT, FRAG.replace("vec4(0.5, 0.5, 0.5, 1.0)", "colour"),
            "does not compile", "p.frag")
    c.case("frag_is_fifo", {"scene.json": SCENE, "p.vert": VERT},
           ["raster", "scene.json", "-o", "out.exr", "--vert", "p.vert", "--frag", "p.frag"],
           "not a regular file (a FIFO)", "p.frag", outputs=["out.exr"], fifo=["p.frag"],
           timeout=20)


def bindings_cases(c):
    def bindings(case_id, text, fragment, **kw):
        c.case(case_id, {"scene.json": SCENE, "p.vert": VERT, "p.frag": FRAG, "b.json": text},
               ["raster", "scene.json", "-o", "out.exr", "--vert", "p.vert", "--frag", "p.frag",
                "--bindings", "b.json", "--ssaa", "1"], fragment, "b.json",
               outputs=["out.exr"], **kw)

    bindings("control_good_bindings", '{"cameraPosition": "viewPos"}', "", exit=0, control=True)
    bindings("malformed", '{"cameraPosition": "viewPos",', "malformed JSON")
    bindings("not_an_object", '["cameraPosition"]', "must be an object")
    bindings("unknown_name", '{"cameraPos": "viewPos"}',
             "'cameraPos' is not a name of the shader contract")
    bindings("wrong_type_number", '{"cameraPosition": 3}', "must map to the program's uniform name")
    bindings("wrong_type_object", '{"cameraPosition": {"name": "viewPos"}}',
             "must map to the program's uniform name")
    bindings("duplicate_key", '{"cameraPosition": "a", "cameraPosition": "b"}', "duplicate key",
             pending="src/raster (bindings JSON keeps the last duplicate)")
    bindings("number_overflow", '{"cameraPosition": 1e400}', "1e400")
    bindings("empty_file", "", "malformed JSON")
    bindings("control_good_uniforms", '{"uniforms": {"ao": 1.0, "tint": [0.5, 0.5, 1]}}', "",
             exit=0, control=True)
    bindings("uniforms_not_an_object", '{"uniforms": [1.0]}', "'uniforms' must be an object")
    bindings("uniform_value_not_a_number", '{"uniforms": {"ao": "one"}}',
             "'ao' must be a finite number")
    bindings("uniform_value_empty", '{"uniforms": {"tint": []}}', "'tint' must be a finite number")
    c.case("bindings_is_fifo", {"scene.json": SCENE, "p.vert": VERT, "p.frag": FRAG},
           ["raster", "scene.json", "-o", "out.exr", "--vert", "p.vert", "--frag", "p.frag",
            "--bindings", "b.json"], "not a regular file (a FIFO)", "b.json",
           outputs=["out.exr"], fifo=["b.json"], timeout=20)


def compare_cases(c):
    beauty = {k: [0.5 if k != "A" else 1.0] * 64 for k in "RGBA"}
    good = exr(8, 8, beauty)

    def compare(case_id, files, test, reference, fragment, names, extra=(), prefix=(), **kw):
        base = {"ref.exr": good}
        base.update(files)
        c.case(case_id, base,
               list(prefix) + ["compare", test, reference, "-o", "report"] + list(extra),
               fragment, names, outputs=["report"] + [e for e in extra if e.endswith(".json")],
               **kw)

    c.case("control_good_compare", {"test.exr": good, "ref.exr": good},
           ["compare", "test.exr", "ref.exr", "-o", "report", "--quiet"], "", "test.exr",
           exit=0, control=True)
    compare("test_not_exr", {"test.png": png(8, 8)}, "test.png", "ref.exr",
            "is a png file, not an OpenEXR image", "test.png")
    compare("missing_beauty", {"test.exr": exr(8, 8, {"N.X": [0] * 64, "N.Y": [0] * 64,
                                                      "N.Z": [1] * 64})},
            "test.exr", "ref.exr", "no beauty layer", "test.exr")
    compare("size_mismatch", {"test.exr": exr(4, 4, {k: [0.5] * 16 for k in "RGBA"})},
            "test.exr", "ref.exr", "4x4", "test.exr")
    compare("test_missing", {}, "test.exr", "ref.exr", "file not found", "test.exr")
    compare("test_truncated", {"test.exr": good[:200]}, "test.exr", "ref.exr",
            "Unexpected end of file", "test.exr")
    compare("test_is_fifo", {}, "test.exr", "ref.exr", "not a regular file (a FIFO)", "test.exr",
            fifo=["test.exr"], timeout=20)
    compare("reference_is_folder", {"test.exr": good}, "test.exr", "refdir", "is a folder",
            "refdir", folders=["refdir"])
    compare("test_bomb", {"test.exr": exr(1, 1, {"R": [0], "G": [0], "B": [0]},
                                          data_window=(90000, 90000))},
            "test.exr", "ref.exr", "90000x90000", "test.exr", prefix=LIMIT)
    compare("json_is_test", {"test.exr": good}, "test.exr", "ref.exr", "is also an input",
            "test.exr", extra=["--json", "test.exr"])
    c.cases[-1]["outputs"] = ["report"]


def output_cases(c):
    def render(case_id, args, fragment, names, files=None, **kw):
        base = {"scene.json": SCENE}
        base.update(files or {})
        c.case(case_id, base, ["render", "scene.json", "--spp", "1"] + args, fragment, names, **kw)

    render("missing_folder", ["-o", "nope/out.exr"], "folder nope does not exist", "nope/out.exr",
           outputs=["nope"])
    render("output_is_folder", ["-o", "out.exr"], "is a folder", "out.exr", folders=["out.exr"])
    render("output_under_file", ["-o", "scene.json/out.exr"], "does not exist",
           "scene.json/out.exr")
    render("output_is_scene", ["-o", "scene.json"], "is also an input", "scene.json")
    render("output_is_texture", ["-o", "tex.exr"], "is also an input", "tex.exr",
           files={"scene.json": textured("tex.exr"), "tex.exr": exr_rgb(4, 4)})
    render("output_is_env_face", ["-o", "env.exr"], "is also an input", "env.exr",
           files={"scene.json": scene_with(environment={"equirect": "env.exr"}),
                  "env.exr": exr_rgb(8, 4)})
    render("output_links_to_scene", ["-o", "link.exr"], "is also an input", "link.exr",
           links=[("link.exr", "scene.json")])
    render("output_same_file_other_path", ["-o", "./sub/../scene.json"], "is also an input",
           "scene.json", folders=["sub"])
    render("preview_is_output", ["-o", "out.exr", "--preview", "out.exr"], "is written twice",
           "out.exr", outputs=["out.exr"])
    render("preview_is_scene", ["-o", "out.exr", "--preview", "scene.json"], "is also an input",
           "scene.json", outputs=["out.exr"])
    render("preview_missing_folder", ["-o", "out.exr", "--preview", "no/p.png"], "does not exist",
           "no/p.png", outputs=["out.exr"])
    render("tables_is_scene", ["-o", "out.exr", "--write-tables", "scene.json"],
           "exists and is not a folder", "scene.json", outputs=["out.exr"])
    render("tables_overwrite_input", ["-o", "out.exr", "--write-tables", "."],
           "would overwrite the input", "irradiance.exr", outputs=["out.exr"],
           files={"scene.json": textured("irradiance.exr"), "irradiance.exr": exr_rgb(4, 4)})
    c.cases[-1]["names"] = "irradiance.exr"
    render("output_dev_null", ["-o", "/dev/null"], "not a regular file", "/dev/null")
    c.case("raster_output_is_scene", {"scene.json": SCENE},
           ["raster", "scene.json", "-o", "scene.json"],
           "is also an input", "scene.json")
    c.case("raster_output_is_frag", {"scene.json": SCENE, "p.vert": VERT, "p.frag": FRAG},
           ["raster", "scene.json", "-o", "p.frag", "--vert", "p.vert", "--frag", "p.frag"],
           "is also an input", "p.frag")
    c.case("raster_precompute_is_scene", {"scene.json": SCENE},
           ["raster", "scene.json", "-o", "out.exr", "--write-precompute", "scene.json"],
           "exists and is not a folder", "scene.json", outputs=["out.exr"])
    c.case("compare_json_is_reference", {"a.exr": exr(4, 4, {k: [0.5] * 16 for k in "RGBA"}),
                                         "b.exr": exr(4, 4, {k: [0.5] * 16 for k in "RGBA"})},
           ["compare", "a.exr", "b.exr", "-o", "report", "--json", "b.exr"], "is also an input",
           "b.exr", outputs=["report"])
    if os.geteuid() != 0:  # root writes anywhere: the case only holds for a user
        render("folder_not_writable", ["-o", "ro/out.exr"], "is not writable", "ro/out.exr",
               folders=["ro"])
        os.chmod(os.path.join(c.root, "folder_not_writable", "ro"), 0o555)


CATEGORIES = {
    "scene": scene_cases, "gltf": gltf_cases, "image": image_cases, "env": env_cases,
    "glsl": glsl_cases, "bindings": bindings_cases, "compare": compare_cases,
    "output": output_cases,
}


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("out_dir")
    p.add_argument("--category", action="append", choices=sorted(CATEGORIES),
                   help="only these (default: all)")
    a = p.parse_args()
    total = 0
    for name in a.category or sorted(CATEGORIES):
        c = Category(a.out_dir, name)
        CATEGORIES[name](c)
        c.save()
        total += sum(1 for k in c.cases if not k.get("control"))
    print(f"make_bad_inputs: {total} bad inputs in {a.out_dir}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
