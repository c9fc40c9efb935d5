#!/usr/bin/env bash
# Installs the Debian 12 packages acc-attack needs, only those that are missing.
# Uses sudo when not run as root. Usage: tools/install-deps.sh
set -euo pipefail

packages=(
  cmake g++ make pkg-config            # toolchain
  dpkg-dev                             # cpack -G DEB: dpkg-shlibdeps for the Depends field
  lintian                              # the .deb test (install.deb): no lintian error
  sumo sumo-tools                      # SUMO 1.15: sumo, libsumocpp, libtracicpp, tools
  libginac-dev                         # exact derivatives of the attack functions (GiNaC 1.8)
  libeigen3-dev libmuparser-dev libpugixml-dev libcli11-dev nlohmann-json3-dev zlib1g-dev
  libgtest-dev libbenchmark-dev        # tests and benchmarks
  gnuplot-nox                          # figures (optional at run time: plot, reproduce)
  xvfb xauth libpng-dev                # the sumo-gui colour test: sumo-gui under Xvfb, its PNG read back
  openmpi-bin libopenmpi-dev           # sweep under mpirun -np N (optional: --jobs works without)
  libnlopt-cxx-dev                     # optimize: NLopt global + local search (optional)
  pybind11-dev python3-dev             # the Python module accattack (for /usr/bin/python3)
  python3-numpy python3-pandas python3-pytest  # its DataFrames and its tests
  clang libclang-rt-14-dev             # tools/run-fuzz.sh: libFuzzer targets (CI runs them)
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
echo "install-deps: installing ${missing[*]}"
"${sudo_cmd[@]}" apt-get update -qq
DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
