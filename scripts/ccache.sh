# Sourced by the build scripts: compile through ccache when it is installed (install-deps.sh
# installs it), so a clean clone on a machine that built wmr-hil before reuses its objects.
# Paths are hashed relative to the clone, so clones at different paths share the cache.
# Sets the array wmr_ccache_args (empty without ccache).
wmr_ccache_args=()
if command -v ccache >/dev/null 2>&1 && [ "${WMR_CCACHE:-1}" != 0 ]; then
  export CCACHE_BASEDIR="${CCACHE_BASEDIR:-$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)}"
  export CCACHE_NOHASHDIR="${CCACHE_NOHASHDIR:-true}"
  export CCACHE_MAXSIZE="${CCACHE_MAXSIZE:-5G}"
  wmr_ccache_args=(-DCMAKE_C_COMPILER_LAUNCHER=ccache -DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
fi
