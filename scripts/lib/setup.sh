# shellcheck shell=bash
# Shared setup of scripts/build-book and scripts/test (sourced, not run).
#
# Idempotent and fast when everything is in place:
#   1. Debian packages the 3D renderer (VTK off screen via EGL/Mesa) and the browser check need
#   2. the virtual environment .venv with the exact versions of constraints.txt
#   3. the JavaScript assets (MathJax 4, plotly.js) from package-lock.json, copied into
#      book/_extra/_vendor, which the book publishes as _vendor/ (html_extra_path)
#   4. the environment for executing notebooks headless

REPO_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
cd "$REPO_ROOT"

log() { printf '\033[1m==> %s\033[0m\n' "$*" >&2; }
die() { printf 'error: %s\n' "$*" >&2; exit 1; }

# Debian packages: chromium (browser check), fonts, and what VTK loads at run time to render
# off screen: EGL + Mesa (llvmpipe) and the X libraries VTK links against.
DDG_APT_PACKAGES=(chromium fonts-dejavu-core libegl1 libegl-mesa0 libgl1 libgl1-mesa-dri
                  libglx-mesa0 libxrender1 libxcursor1 libxfixes3 libx11-6)

ddg_system_packages() {
    local py="${PYTHON:-python3}" missing=() pkg sudo=()
    if ! "$py" -c 'import venv, ensurepip' >/dev/null 2>&1; then
        missing+=("python3-venv")
    fi
    if ! command -v dpkg-query >/dev/null 2>&1 || ! command -v apt-get >/dev/null 2>&1; then
        log "no apt/dpkg here: make sure these are installed: ${DDG_APT_PACKAGES[*]}"
        return 0
    fi
    for pkg in "${DDG_APT_PACKAGES[@]}"; do
        if ! dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed"; then
            missing+=("$pkg")
        fi
    done
    [ "${#missing[@]}" -eq 0 ] && return 0
    if [ "$(id -u)" -ne 0 ]; then
        command -v sudo >/dev/null 2>&1 || die "need root or sudo to install: ${missing[*]}"
        sudo=(sudo)
    fi
    log "installing Debian packages: ${missing[*]}"
    "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get update -qq
    "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive \
        apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
}

ddg_venv() {
    local py="${PYTHON:-python3}"
    if [ ! -x .venv/bin/python ]; then
        "$py" -c 'import sys; sys.exit(sys.version_info < (3, 11))' \
            || die "Python >= 3.11 is needed ($py is $("$py" --version 2>&1))"
        log "creating .venv"
        "$py" -m venv .venv
    fi
    # Reinstall only when the dependency declaration changed (ddg itself is editable).
    local stamp=.venv/.ddg-installed want
    want="$(cat pyproject.toml constraints.txt | sha256sum | cut -d' ' -f1)"
    if [ ! -f "$stamp" ] || [ "$(cat "$stamp")" != "$want" ]; then
        log "installing Python packages (constraints.txt)"
        local t0=$SECONDS
        .venv/bin/python -m pip install -q --disable-pip-version-check --upgrade pip
        .venv/bin/python -m pip install -q --disable-pip-version-check \
            -c constraints.txt -e '.[book,test]'
        echo "$want" > "$stamp"
        log "Python packages installed ($((SECONDS - t0)) s)"
    fi
}

ddg_js_assets() {
    command -v npm >/dev/null 2>&1 || die "npm (Node.js) is needed to fetch MathJax and plotly.js"
    local lock_hash
    lock_hash="$(sha256sum package-lock.json | cut -d' ' -f1)"
    if [ ! -f node_modules/.ddg-installed ] || [ "$(cat node_modules/.ddg-installed)" != "$lock_hash" ]; then
        log "fetching JavaScript assets (npm ci)"
        npm ci --no-audit --no-fund --ignore-scripts --loglevel=error
        echo "$lock_hash" > node_modules/.ddg-installed
    fi
    local vendor=book/_extra/_vendor
    if [ ! -f "$vendor/.ddg-installed" ] || [ "$(cat "$vendor/.ddg-installed")" != "$lock_hash" ]; then
        log "copying MathJax and plotly.js into $vendor"
        rm -rf "$vendor"
        local mj=node_modules/mathjax dst="$vendor/mathjax"
        local font=node_modules/@mathjax/mathjax-newcm-font
        mkdir -p "$dst/fonts/mathjax-newcm-font" "$vendor/plotly"
        # MathJax 4: the combined TeX->CHTML component plus what it loads on demand, and its
        # default font (served from _vendor/mathjax/fonts: loader.paths.fonts in _config.yml)
        cp "$mj/tex-chtml.js" "$mj/LICENSE" "$dst/"
        cp -r "$mj/input" "$mj/output" "$mj/a11y" "$mj/sre" "$mj/ui" "$dst/"
        cp -r "$font/chtml" "$font/chtml.js" "$font/package.json" "$dst/fonts/mathjax-newcm-font/"  # Apache-2.0
        # plotly.js partial bundle with the 3D traces (Mesh3d); see ddg.plotting.PLOTLY_BUNDLE
        cp node_modules/plotly.js-gl3d-dist-min/plotly-gl3d.min.js "$vendor/plotly/"
        cp node_modules/plotly.js-gl3d-dist-min/LICENSE "$vendor/plotly/"
        echo "$lock_hash" > "$vendor/.ddg-installed"
    fi
}

ddg_runtime_env() {
    # Notebooks render with PyVista off screen and emit static PNGs; no display is used.
    export PYVISTA_OFF_SCREEN=true
    export PYVISTA_JUPYTER_BACKEND=static
    if [ -z "${DISPLAY:-}" ]; then
        # go straight to EGL (Mesa llvmpipe) instead of failing on X first
        export VTK_DEFAULT_OPENGL_WINDOW="${VTK_DEFAULT_OPENGL_WINDOW:-vtkEGLRenderWindow}"
    fi
    # MPLBACKEND is left unset: the notebook kernels use matplotlib's inline backend
    # (MPLBACKEND=Agg would make plt.show() in a notebook display nothing), and plain
    # scripts fall back to Agg by themselves when there is no display.
    unset MPLBACKEND
    export JUPYTER_PLATFORM_DIRS=1
    export PYDEVD_DISABLE_FILE_VALIDATION=1
    export PIP_DISABLE_PIP_VERSION_CHECK=1
    export PATH="$REPO_ROOT/.venv/bin:$PATH"
}

ddg_setup() {
    ddg_system_packages
    ddg_venv
    ddg_js_assets
    ddg_runtime_env
}
