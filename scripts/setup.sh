#!/usr/bin/env bash
# Installs what the project needs on Debian 12 (root) and builds the workspace.
# Idempotent: packages already installed, a venv already matching requirements.txt and an
# up-to-date build are left alone, so a second run takes seconds.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/env.sh"
cd "$MW_ROOT"

# 1. Debian packages
mapfile -t pkgs < <(grep -v '^#' scripts/apt-packages.txt | tr ' ' '\n' | grep -v '^$')
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  mw_log "installing ${#missing[@]} Debian packages: ${missing[*]}"
  SUDO=""; [ "$(id -u)" = 0 ] || SUDO=sudo
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

# 2. Python venv with the pinned packages (cantools for the DBC generator and the tests)
stamp="$MW_VENV/.requirements.sha256"
want=$(sha256sum requirements.txt | cut -d' ' -f1)
if [ ! -x "$MW_VENV/bin/python" ] || [ "$(cat "$stamp" 2>/dev/null)" != "$want" ]; then
  mw_log "creating $MW_VENV from requirements.txt"
  /usr/bin/python3 -m venv "$MW_VENV"
  "$MW_VENV/bin/pip" install -q --disable-pip-version-check -r requirements.txt
  echo "$want" > "$stamp"
fi
touch "$MW_VENV/CATKIN_IGNORE"

# 3. Public DBCs from registries (opendbc's TSS2 DBCs, strym's RAV4 DBCs) for the differential test
"$MW_VENV/bin/python" src/can_to_ros/scripts/fetch_public_dbcs.py --out "$MW_CACHE/dbc"

# 4. Build
bash scripts/build.sh
