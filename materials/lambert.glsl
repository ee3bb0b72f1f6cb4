// Lambertian diffuse term. GLSL twin of lambert.h (docs/CODE_STYLE.md 2: same names,
// argument order and doc lines; keep the two files side by side when editing either).
// GLSL 330/410: function definitions only, no #version, no main; #included textually.
#ifndef PLUMB_LAMBERT_GLSL
#define PLUMB_LAMBERT_GLSL

#ifndef PLUMB_PI
#define PLUMB_PI 3.14159265358979323846
#endif

// Lambert 1760, "Photometria": the diffuse BRDF of an ideal matte surface is albedo / pi;
// this returns the 1 / pi factor (Filament's Fd_Lambert), multiplied by the diffuse colour by
// the caller.
float Fd_Lambert() { return 1.0 / PLUMB_PI; }

#endif  // PLUMB_LAMBERT_GLSL
