#!/usr/bin/env bash
# scripts/bench-povray.sh [RUNS] [PEERS]: illum's ray tracer beside POV-Ray 3.7 on the peers'
# two scenes (glass sphere over a checkerboard; the Cornell box with a mirror and a glass
# sphere), 1920×1080, whole process, RUNS runs each alternately (default 5), medians.
# A developer tool: it needs `povray` (apt-get install -y povray) and a checkout of the
# peers (default ../shared/peers); tests and the README's commands do not use it.
# illum's scenes are written here with the peers' settings (scenes/*.json there): the
# spheres as `primitive = "sphere"`, the checkerboard and the box as the peers' meshes.
set -euo pipefail
cd "$(dirname "$0")/.."
runs=${1:-5}
peers=$(cd "${2:-../shared/peers}" && pwd)
pov=$peers/povray
command -v povray > /dev/null || { echo "bench-povray: povray is not installed" >&2; exit 2; }
cargo build --release -q
illum=$PWD/target/release/illum
work=$(mktemp -d /tmp/illum-bench-povray.XXXXXX)
trap 'rm -rf "$work"' EXIT
mkdir -p "$work/glass" "$work/cornell"

# The glass scene: checker wall and floor (constant colour), a glass sphere η 1.5, k_t 1.
python3 "$pov/tools/make_checker.py" scene "$pov/scenes/glass.json" --outdir "$work/glass" > /dev/null
python3 "$pov/tools/make_pov.py" "$pov/scenes/glass.json" --meshdir "$work/glass" \
  --width 1920 --height 1080 -o "$work/glass/scene.pov"
cat > "$work/glass/scene.toml" <<TOML
objects = [
  { name = "wall", mesh = "wall.obj" },
  { name = "floor", mesh = "floor.obj" },
  { name = "glass sphere", primitive = "sphere", material = "glass", translate = [0.45, 0.05, 0.3] },
]
[image]
width = 1920
height = 1080
background = [0.2, 0.4, 0.8]
[camera]
eye = [1.0, 1.2, 5.4]
target = [0.25, 0.6, 0.0]
fov_y = 40
[render]
renderer = "raytrace"
[trace]
max_depth = 16
adc_bailout = 0
[ambient]
intensity = 0
[materials.glass]
ka = 0
kd = 0
ks = 0
kt = 1
eta = 1.5
TOML

# The Cornell box (CornellBox-Sphere without its two mesh spheres) with a mirror sphere
# and a glass sphere (η 2.5, k_t 0.9), one point light, hard shadows, depth 5. The lamp
# is white and unlit and casts no shadow (POV-Ray's no_shadow).
python3 "$pov/tools/make_pov.py" "$pov/scenes/cornell_analytic.json" --meshdir "$work/cornell" \
  --width 1920 --height 1080 -o "$work/cornell/scene.pov"
python3 - "$PWD/models/cornell-box" "$work/cornell" <<'PY'
import sys
src, out = sys.argv[1], sys.argv[2]
lines = open(src + "/CornellBox-Sphere.obj").read().splitlines(True)
shared = [l for l in lines if l.split()[:1] in (["v"], ["vn"], ["vt"])]
parts, group = {"box": [], "lamp": []}, None
for l in lines:
    t = l.split()
    if t and t[0] == "g":
        group = t[1]
    if t and t[0] in ("f", "usemtl", "g", "s"):
        if group in ("leftSphere", "rightSphere"):
            continue
        parts["lamp" if group == "light" else "box"].append(l)
for name, faces in parts.items():
    open(f"{out}/{name}.obj", "w").writelines(["mtllib box.mtl\n"] + shared + faces)
mtl = open(src + "/CornellBox-Sphere.mtl").read()
i = mtl.index("newmtl light")
j = mtl.find("newmtl", i + 5)
lamp = "newmtl light\nKd 1 1 1\nKa 0 0 0\nKs 0 0 0\nillum 0\n\n"
open(f"{out}/box.mtl", "w").write(mtl[:i] + lamp + (mtl[j:] if j > 0 else ""))
PY
cat > "$work/cornell/scene.toml" <<TOML
objects = [
  { name = "box", mesh = "box.obj" },
  { name = "lamp", mesh = "lamp.obj", cast_shadows = false },
  { name = "mirror sphere", primitive = "sphere", material = "mirror", scale = 0.32635, translate = [-0.4214, 0.3321, -0.28] },
  { name = "glass sphere", primitive = "sphere", material = "glass", scale = 0.32635, translate = [0.44584, 0.3321, 0.37675] },
]
[image]
width = 1920
height = 1080
background = [0, 0, 0]
[camera]
eye = [0.0, 0.8, 3.4]
target = [0.0, 0.8, 0.0]
fov_y = 38
[render]
renderer = "raytrace"
[trace]
max_depth = 5
adc_bailout = 0
[ambient]
intensity = 0.1
[[lights]]
type = "point"
position = [-0.005, 1.57, -0.03]
intensity = 1
shadows = true
[materials.mirror]
ka = 0.01
kd = 0.01
ks = 0
kr = 0.95
[materials.glass]
ka = 0
kd = 0
ks = 0
kt = 0.9
eta = 2.5
kr = 1
TOML

median() { sort -n | awk '{a[NR] = $1} END {print (NR % 2) ? a[(NR + 1) / 2] : (a[NR / 2] + a[NR / 2 + 1]) / 2}'; }
seconds() { /usr/bin/time -f %e "$@" 2>&1 > /dev/null | tail -1; }
printf '%-8s %14s %10s %7s  %s\n' scene "POV-Ray s" "illum s" ratio "pixels differing by more than 2/255"
for s in glass cornell; do
  cd "$work/$s"
  : > pov.txt; : > illum.txt
  for _ in $(seq "$runs"); do
    seconds bash "$pov/tools/povrender.sh" scene.pov pov.png 1920 1080 "$(nproc)" >> pov.txt
    seconds "$illum" render scene.toml -o illum.png >> illum.txt
  done
  p=$(median < pov.txt); i=$(median < illum.txt)
  diff=$(python3 - pov.png illum.png <<'PY'
import struct, sys, zlib
def pixels(path):
    data, pos, idat = open(path, "rb").read(), 8, b""
    while pos < len(data):
        (n,) = struct.unpack(">I", data[pos:pos + 4]); kind = data[pos + 4:pos + 8]
        if kind == b"IHDR": w, h = struct.unpack(">II", data[pos + 8:pos + 16])
        if kind == b"IDAT": idat += data[pos + 8:pos + 8 + n]
        pos += 12 + n
    raw, stride, prev, out = zlib.decompress(idat), w * 3, bytearray(w * 3), []
    for r in range(h):
        f, line = raw[r * (stride + 1)], bytearray(raw[r * (stride + 1) + 1:(r + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - 3] if i >= 3 else 0; b = prev[i]; c = prev[i - 3] if i >= 3 else 0
            if f == 1: line[i] = (line[i] + a) & 255
            elif f == 2: line[i] = (line[i] + b) & 255
            elif f == 3: line[i] = (line[i] + (a + b) // 2) & 255
            elif f == 4:
                p = a + b - c; pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        out.append(bytes(line)); prev = line
    return w, h, out
(w, h, a), (_, _, b) = pixels(sys.argv[1]), pixels(sys.argv[2])
bad = sum(1 for ra, rb in zip(a, b) for x in range(w)
          if max(abs(ra[3 * x + k] - rb[3 * x + k]) for k in range(3)) > 2)
print(f"{bad} of {w * h} ({100 * bad / (w * h):.2f}%)")
PY
)
  printf '%-8s %14.2f %10.2f %6.1fx  %s\n' "$s" "$p" "$i" "$(awk -v a="$p" -v b="$i" 'BEGIN{print a / b}')" "$diff"
  cd - > /dev/null
done
