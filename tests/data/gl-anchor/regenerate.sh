#!/usr/bin/env bash
# Rebuilds gl-anchor (Mesa llvmpipe through OSMesa, ../shared/ref/gl-anchor)
# and regenerates every file of tests/data/gl-anchor/:
#   make_inputs.py -> *.txt, gl-anchor raw -> *.png + *.f32,
#   gl-anchor bench --scene sphere --frames 1 -> sphere-opengl.png.
# Needs (Debian 12): cmake g++ pkgconf libosmesa6-dev libglm-dev
# libopenimageio-dev python3. Run from anywhere; paths are taken relative to
# the repository root, beside which ../shared lies.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../../.." && pwd)"
cd "$root"

ref=../shared/ref/gl-anchor
cmake -S "$ref" -B build/gl-anchor
cmake --build build/gl-anchor -j
bin=build/gl-anchor/gl-anchor

python3 "$here/make_inputs.py" "$here" >/dev/null
for f in shared-edge perspective; do
    cmp "$here/$f.txt" "$ref/examples/$f.txt"
done

log="$(mktemp)"
tmp="$(mktemp -d)"
trap 'rm -rf "$log" "$tmp"' EXIT

check_llvmpipe() {
    if ! grep -q 'GL_RENDERER="llvmpipe' "$log"; then
        cat "$log" >&2
        echo "regenerate.sh: renderer is not llvmpipe" >&2
        exit 1
    fi
}

for name in shared-edge fan ties grid-jitter gradient perspective depth-order; do
    "$bin" raw "$here/$name.txt" "$here/$name.png" --depth "$here/$name.f32" 2>"$log"
    check_llvmpipe
done

# Textured: the reference program's example and a receding quad of our own.
cp "$ref/examples/checker.png" "$ref/examples/textured-quad.txt" "$here/"
python3 - "$here/textured-perspective.txt" <<'PY'
import sys
verts = {'bl': (-0.9, -0.9, 1.0, 0.0, 0.0), 'br': (0.9, -0.9, 1.0, 4.0, 0.0),  # ndc x, y, w, u, v
         'tr': (0.4, 0.8, 3.0, 4.0, 4.0), 'tl': (-0.4, 0.8, 3.0, 0.0, 4.0)}
def v(k):
    x, y, w, u, t = verts[k]
    return f"{x*w:.6g} {y*w:.6g} 0 {w:.6g} 1 1 1 1 {u:.6g} {t:.6g}"
lines = ["# A receding quad (near edge w = 1, far edge w = 3), white, texture coordinates",
         "# repeating 4 times each way: minified towards the top, magnified at the bottom.",
         "# --format xyzwrgbauv --texture checker.png", "128 128",
         " ".join([v('bl'), v('br'), v('tr')]), " ".join([v('bl'), v('tr'), v('tl')])]
open(sys.argv[1], 'w').write("\n".join(lines) + "\n")
PY
tex=(--format xyzwrgbauv --texture "$here/checker.png")
"$bin" raw "$here/textured-quad.txt" "$here/textured-quad-repeat-nearest.png" "${tex[@]}" --min nearest --mag nearest 2>"$log"
check_llvmpipe
for wrap in clamp mirror; do
    "$bin" raw "$here/textured-quad.txt" "$here/textured-quad-$wrap.png" "${tex[@]}" --min linear --mag linear \
        --wrap "$wrap" 2>"$log"
    check_llvmpipe
done
for min in nearest linear nearest_mipmap_nearest linear_mipmap_nearest nearest_mipmap_linear linear_mipmap_linear; do
    mag=linear
    [[ $min == nearest ]] && mag=nearest
    "$bin" raw "$here/textured-perspective.txt" "$here/textured-perspective-$min.png" "${tex[@]}" --min "$min" \
        --mag "$mag" 2>"$log"
    check_llvmpipe
done

"$bin" bench --scene sphere --frames 1 --out "$tmp" >/dev/null 2>"$log"
check_llvmpipe
cp "$tmp/sphere.png" "$here/sphere-opengl.png"

echo "regenerated 7 raw inputs with their .png/.f32 renders, 9 textured renders and sphere-opengl.png in $here"
