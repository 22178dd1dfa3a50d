#!/usr/bin/env bash
# Best-effort system packages for the independent references: libblas3/liblapack3 (OpenSeesPy's
# binary needs them), calculix-ccx (CalculiX) and chromium (tests/test_explorer_browser.py drives
# Debian's /usr/bin/chromium with playwright). Installed with apt-get when running as root on
# Debian/Ubuntu; otherwise a hint is printed and the build goes on.
set -u
missing=()
ldconfig -p 2>/dev/null | grep -q 'libblas.so.3 ' || missing+=(libblas3)
ldconfig -p 2>/dev/null | grep -q 'liblapack.so.3 ' || missing+=(liblapack3)
command -v ccx >/dev/null 2>&1 || missing+=(calculix-ccx)
[ -x /usr/bin/chromium ] || missing+=(chromium)
[ ${#missing[@]} -eq 0 ] && exit 0
if command -v apt-get >/dev/null 2>&1 && [ "$(id -u)" = 0 ]; then
  echo "installing system packages: ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq >/dev/null && apt-get install -y -qq "${missing[@]}" >/dev/null && exit 0
fi
echo "note: missing system packages ${missing[*]}; install them (apt-get install ${missing[*]})" >&2
echo "      for OpenSeesPy, CalculiX and the browser test. Without them the tests that need them" >&2
echo "      are skipped." >&2
exit 0
