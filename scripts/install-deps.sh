#!/usr/bin/env bash
# Installs basereact's Debian 12 build and test dependencies; does nothing when all are present.
# ffmpeg is optional (MP4/GIF from rendered frames): `apt-get install ffmpeg`.
# Used by scripts/run.sh, scripts/test.sh and .ci/run. Must run as root (or with sudo) when something is missing.
set -euo pipefail

packages=(
  cmake g++ make git
  libmujoco-dev libmujoco-samples libqhull-dev   # MuJoCo 2.2.2; its CMake target needs libqhull_r headers
  libeigen3-dev libnlopt-cxx-dev libtinyxml2-dev  # tinyxml2: MJCF editing (the truth model)
  libtomlplusplus-dev libcli11-dev libfmt-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libosmesa6-dev liblodepng-dev zlib1g-dev       # offscreen rendering, PNG (src/render)
  gnuplot-nox fonts-dejavu-core                  # plots (pngcairo, svg); one fixed font
  python3                                        # tests: the generated models are up to date
  python3-pytest                                 # tests: the reports (python/tests, ctest PythonReports)
  pybind11-dev python3-pybind11 python3-numpy    # the Python module basereact._core (cmake/python.cmake)
  jupyter-nbconvert python3-ipykernel            # tests: the example notebook (ctest PythonNotebook)
  python3-pandas python3-matplotlib              # DataFrames and plots of the module and notebook
  clang-format-14 clang-tidy-14                  # style checks (scripts/check-format.sh, check-tidy.sh)
  doxygen                                        # the public headers' docs (scripts/check-docs.sh)
  chromium nodejs                                # tests: report.html in a headless browser (ReportBrowser)
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

echo "install-deps: installing ${missing[*]}" >&2
sudo=""
if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq
$sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
