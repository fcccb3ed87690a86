#!/usr/bin/env bash
# illum beside Mesa's llvmpipe on the peers' benchmark scene, in one run on this machine:
# builds the llvmpipe peer from ../shared/peers (it apt-get installs Mesa's dev packages),
# writes the same scene for illum (the keys the peers' README lists: back faces culled,
# no min(1,·) clamp, the spot's cone = cutoff_deg, averaged normals, the peer's own OBJ
# meshes), times both at 1920x1080 and prints the table with ratios. Alternates the two
# renderers per workload so both see the same machine load. A developer tool: the tests
# and the README's two commands do not need ../shared.
#   scripts/bench-peers.sh [FRAMES] [PEERS_DIR]      (defaults: 15, ../shared/peers)
set -euo pipefail
cd "$(dirname "$0")/.."
frames=${1:-15}
peers=$(cd "${2:-../shared/peers}" && pwd)
peer=$("$peers/llvmpipe/build.sh" | tail -1)
meshes=$(dirname "$peer")/meshes
cargo build --release -q
illum=$PWD/target/release/illum
work=$(mktemp -d /tmp/illum-bench-peers.XXXXXX)
trap 'rm -rf "$work"' EXIT
export LP_NUM_THREADS=$(nproc)

# The peers' llvmpipe/scenes/bench.json, in illum's scene format.
scene() { # MESH SHADING
  cat <<TOML
[image]
width = 1920
height = 1080
background = [0, 0, 0]
[camera]
eye = [0, 0, 3]
target = [0, 0, 0]
up = [0, 1, 0]
fov_y = 45
near = 0.1
far = 100
[render]
shading = "$2"
back_faces = "cull"
[ambient]
intensity = [0.2, 0.2, 0.2]
[[lights]]
type = "point"
position = [2, 2, 2]
intensity = [1, 1, 1]
attenuation = [1, 0.05, 0.01]
attenuation_clamp = false
[[lights]]
type = "spot"
position = [-2, 0.5, 2]
direction = [2, -0.5, -2]
intensity = [0.8, 0.4, 0.2]
attenuation = [1, 0, 0]
attenuation_clamp = false
exponent = 8
cone = 20
[materials.blue]
ka = [0.2, 0.3, 0.6]
kd = [0.2, 0.3, 0.6]
ks = [0.6, 0.6, 0.6]
ns = 32
[[objects]]
mesh = "$1"
material = "blue"
normals = "average"
TOML
}

# llvmpipe's time is its frame and glFinish, without reading the pixels back: illum's
# comparable time is its frame in the tiles (`draw`, plus `maps`, none here); the frame
# with the display stage to 8-bit pixels (`ms/frame`) is shown beside it.
printf '%-14s %12s %10s %8s %16s\n' workload "llvmpipe ms" "illum ms" ratio "illum+display ms"
for mesh in sphere_5k sphere_1m; do
  for sh in flat gouraud phong; do
    scene "$meshes/$mesh.obj" "$sh" > "$work/$mesh-$sh.toml"
    lp=$("$peer" "$peers/llvmpipe/scenes/bench.json" --mesh "$meshes/$mesh.obj" --shading "$sh" \
         --cull --time "$frames" --warmup 3 -q | awk -F, '/^CSV/{print $7}')
    out=$("$illum" bench --scene "$work/$mesh-$sh.toml" --frames "$frames" 2>/dev/null)
    draw=$(echo "$out" | awk '/^(maps|draw) /{s += $2} END{print s}')
    total=$(echo "$out" | awk '/^ms\/frame/{print $2}')
    printf '%-14s %12.2f %10.2f %7.1fx %16.2f\n' "${mesh#sphere_} $sh" "$lp" "$draw" \
      "$(awk -v a="$lp" -v b="$draw" 'BEGIN{print a / b}')" "$total"
  done
done
