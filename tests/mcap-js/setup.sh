#!/usr/bin/env bash
# Installs the pinned packages of package-lock.json into tests/mcap-js/node_modules.
# Idempotent: skips npm when node_modules was installed from this very lock file. Fails (exit 1)
# with a clear message when npm or the registry cannot be reached: the cross-check must then
# fail, never pass silently.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")"

stamp=node_modules/.wmr-installed-lock.json
if [[ -f "$stamp" ]] && cmp -s package-lock.json "$stamp"; then
  echo "tests/mcap-js: node_modules is up to date with package-lock.json"
  exit 0
fi
if ! command -v npm >/dev/null 2>&1; then
  echo "tests/mcap-js/setup.sh: npm not found (Debian package: npm)" >&2
  exit 1
fi
if ! timeout 240 npm ci --no-audit --no-fund; then
  echo "tests/mcap-js/setup.sh: 'npm ci' failed: is the npm registry reachable? The @mcap/core" \
       "cross-check of recorder/mcap cannot run without it." >&2
  exit 1
fi
cp package-lock.json "$stamp"
