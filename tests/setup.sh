#!/usr/bin/env bash
# Installs what building and testing need on a fresh Debian machine, and
# nothing that is already there:
#   * libclang (the `fmi` crate's bindings are generated with bindgen),
#     valgrind (tests/memcheck.sh) and libtbb12 (ecos, an SSP master the
#     tests run the systems in);
#   * a Python venv in .venv with the pinned packages of
#     tests/python/requirements.txt (fmpy, pytest, numpy).
set -euo pipefail
cd "$(dirname "$0")/.."

MISSING=""
for pkg in libclang-dev valgrind libtbb12; do
    if ! dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q 'install ok installed'; then
        MISSING="$MISSING $pkg"
    fi
done
if [ -n "$MISSING" ]; then
    echo "setup: installing$MISSING" >&2
    SUDO=""
    if [ "$(id -u)" != 0 ]; then SUDO="sudo"; fi
    $SUDO apt-get update -qq
    # shellcheck disable=SC2086
    DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq $MISSING >/dev/null
fi

if [ ! -x .venv/bin/python ]; then
    echo "setup: creating .venv" >&2
    python3 -m venv .venv
fi
if ! cmp -s tests/python/requirements.txt .venv/.installed-requirements 2>/dev/null; then
    echo "setup: installing tests/python/requirements.txt into .venv" >&2
    .venv/bin/pip install -q --disable-pip-version-check -r tests/python/requirements.txt
    cp tests/python/requirements.txt .venv/.installed-requirements
fi
