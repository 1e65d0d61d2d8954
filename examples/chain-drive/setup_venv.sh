#!/usr/bin/env bash
# Makes examples/chain-drive/.venv (python3 -m venv) and installs the pinned requirements.txt
# into it, again only when that file changes. Prints the venv's python.
# env: CHAIN_DRIVE_VENV overrides the venv's path.
set -euo pipefail
HERE=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
VENV=${CHAIN_DRIVE_VENV:-$HERE/.venv}
if [[ ! -x $VENV/bin/python ]]; then
    python3 -m venv "$VENV" >&2 || {
        echo "chain-drive: python3 -m venv failed (Debian: apt-get install python3-venv)" >&2
        exit 1
    }
fi
stamp=$(sha256sum "$HERE/requirements.txt" | cut -d' ' -f1)
if [[ $(cat "$VENV/.requirements.sha256" 2>/dev/null) != "$stamp" ]]; then
    echo "chain-drive: installing requirements.txt into $VENV" >&2
    "$VENV/bin/python" -m pip install --quiet --disable-pip-version-check -r "$HERE/requirements.txt" >&2
    echo "$stamp" >"$VENV/.requirements.sha256"
fi
echo "$VENV/bin/python"
