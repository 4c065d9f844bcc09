#!/usr/bin/env bash
# The module graph as the CMake files declare it: one line per fdslam module with the fdslam modules it
# links (PUBLIC and PRIVATE) and the heavy third-party libraries (libtorch, Open3D, Ceres) it links itself.
#   scripts/module_graph.sh
set -euo pipefail
cd "$(dirname "$0")/.."
for f in src/fdslam/*/CMakeLists.txt; do
  # the fdslam_module(...) call, joined onto one line
  call=$(awk '/fdslam_module\(/{on=1} on{printf "%s ", $0} on&&/\)/{exit}' "$f")
  [[ -n $call ]] || continue
  name=$(sed -E 's/.*fdslam_module\(([a-z_]+).*/\1/' <<< "$call")
  deps=$(grep -oE 'fdslam::[a-z_]+' <<< "$call" | sed 's/fdslam:://' | tr '\n' ' ' || true)
  heavy=$(grep -oE 'TORCH_LIBRARIES|Open3D::Open3D|Ceres::ceres' <<< "$call" | sed 's/\${TORCH_LIBRARIES}/libtorch/; s/TORCH_LIBRARIES/libtorch/; s/Open3D::Open3D/Open3D/; s/Ceres::ceres/Ceres/' | tr '\n' ' ' || true)
  printf '%-13s -> %s%s\n' "$name" "${deps:-(none)}" "${heavy:+ [${heavy% }]}"
done
app=$(grep -oE 'fdslam::[a-z_]+' src/fdslam/app/CMakeLists.txt | sed 's/fdslam:://' | sort -u | grep -vx app | tr '\n' ' ' || true)
printf '%-13s -> %s\n' app "$app"
