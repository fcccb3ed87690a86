#!/usr/bin/env bash
# Regenerates the README gallery (docs/images/gallery/) from the shipped scenes with the
# release binary: the ray tracer's scenes, the same transparent scene in both renderers,
# the Mach-band scene under Gouraud and Phong with its scanline profile, the shadow scene
# and the area-light scene in both renderers, the mirror sphere in both, two sweeps (n_s, k_d),
# docs/images/display-photo-halftone.png and the grazing highlight without and with w(θ).
# Takes a few minutes on two cores (frosted glass is the slow one).
#   scripts/gallery.sh
set -euo pipefail
cd "$(dirname "$0")/.."

cargo build --release
illum=./target/release/illum
out=docs/images/gallery
mkdir -p "$out"

# Ray tracer (each scene names renderer = "raytrace" and its own [trace] settings).
"$illum" render scenes/glass-sphere.toml -o "$out/glass-sphere.png"
"$illum" render scenes/cornell.toml -o "$out/cornell.png"
"$illum" render scenes/frosted.toml -o "$out/frosted.png"

# The same transparent scene: k_t blending without bending, then Snell refraction.
"$illum" render scenes/glass-pair.toml --renderer raster -o "$out/glass-pair-raster.png"
"$illum" render scenes/glass-pair.toml --renderer raytrace -o "$out/glass-pair-raytrace.png"

# Mach bands: Gouraud and Phong, and row 160 (through the cylinder) of both.
"$illum" render scenes/mach-bands.toml --shading gouraud -o "$out/mach-bands-gouraud.png"
"$illum" render scenes/mach-bands.toml --shading phong -o "$out/mach-bands-phong.png"
(
  cd "$out" # the plot labels each curve with the file name it is given
  "../../../$illum" plot scanline mach-bands-gouraud.png mach-bands-phong.png \
    --row 160 --from 60 --to 205 --span 2 -o mach-bands-scanline.png
)

# Shadows: shadow maps in the rasterizer, shadow rays in the ray tracer.
if [ -f scenes/shadows.toml ]; then
  "$illum" render scenes/shadows.toml --size 480x360 --renderer raster \
    -o "$out/shadows-raster.png"
  "$illum" render scenes/shadows.toml --size 480x360 --renderer raytrace --samples 2 \
    -o "$out/shadows-raytrace.png"
fi

# An area light: its samples' shadow maps in the rasterizer, jittered shadow rays in the
# ray tracer; the same umbra and penumbra.
"$illum" render scenes/area-light.toml --renderer raster -o "$out/area-light-raster.png"
"$illum" render scenes/area-light.toml --renderer raytrace --samples 2 \
  -o "$out/area-light-raytrace.png"

# A mirror sphere: an environment map in the rasterizer, traced reflections in the ray
# tracer.
"$illum" render scenes/mirror.toml --renderer raster -o "$out/mirror-raster.png"
"$illum" render scenes/mirror.toml --renderer raytrace --samples 2 -o "$out/mirror-raytrace.png"

# Varying n_s and k_d on the default scene (illum sweep: one render per value, labelled);
# the single renders go to a scratch directory, the contact sheets to the gallery.
sweeps=$(mktemp -d)
trap 'rm -rf "$sweeps"' EXIT
"$illum" sweep --set materials.porcelain.ns=3,15,60,250 --size 320x240 -o "$sweeps/sweep-ns.png"
"$illum" sweep --set materials.porcelain.kd=0.15,0.4,0.75,1 --size 320x240 -o "$sweeps/sweep-kd.png"
cp "$sweeps/sweep-ns.png" "$sweeps/sweep-kd.png" "$out/"

# The display stage on an image read back from a PNG (illum display): a render of the
# default scene halftoned with 3 x 3 cells (grey).
"$illum" render --size 320x240 -o "$sweeps/photo.png"
"$illum" display "$sweeps/photo.png" --halftone 3 --grey -o docs/images/display-photo-halftone.png

# Intensity attenuation with the min(1, ·) clamp, and without it on the warm light.
"$illum" render scenes/attenuation.toml --size 480x200 -o "$out/attenuation.png"
"$illum" render scenes/attenuation.toml --size 480x200 --set 'lights[0].attenuation_clamp=false' \
  -o "$out/attenuation-unclamped.png"

# w(θ) in the specular term: the grazing highlight with w constant, then weighted.
"$illum" render scenes/fresnel-highlight.toml --specular-fresnel off -o "$out/fresnel-off.png"
"$illum" render scenes/fresnel-highlight.toml -o "$out/fresnel-on.png"

ls -l "$out"
