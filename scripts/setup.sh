# What the project needs from the system, in one place; sourced by
# scripts/run-study, scripts/test and scripts/bench so that none of them
# depends on another having run first. Each `need_*` function checks one
# piece and installs it when it is missing, after one line saying what and
# why; where it cannot install (not root, no apt-get), it prints one line
# naming the package and the command that installs it, and exits 1.
#
#   need_build     libclang-dev: bindgen, run by the driver's `fmi` crate
#                  (fmi-sys) at build time, loads libclang
#   need_browser   chromium, chromium-driver: the explorer's browser test
#   need_fmi_sim   fmi-sim 0.7.0 from crates.io: a third FMI importer (tests)
#   need_venv      .venv with the pinned requirements.txt (tests, benchmarks)

setup_say() { printf '== %s\n' "$*" >&2; }

# Installs Debian packages "$@" (already known to be missing); $why says what
# needs them.
setup_apt_install() {
    local why="$1"
    shift
    if [ "$(id -u)" != 0 ] || ! command -v apt-get >/dev/null 2>&1; then
        printf 'setup: missing Debian package(s) %s (%s); install with: sudo apt-get install %s\n' \
            "$*" "$why" "$*" >&2
        exit 1
    fi
    setup_say "installing $* with apt-get: $why (once per machine)"
    if [ -z "${SETUP_APT_UPDATED:-}" ]; then
        apt-get update -qq >/dev/null
        SETUP_APT_UPDATED=1
    fi
    # apt-get's own chatter (debconf notes) is kept for a failure only.
    local log
    log=$(mktemp)
    if ! DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "$@" >"$log" 2>&1; then
        cat "$log" >&2
        rm -f "$log"
        printf 'setup: apt-get could not install %s (%s); try: sudo apt-get install %s\n' \
            "$*" "$why" "$*" >&2
        exit 1
    fi
    rm -f "$log"
}

# The Debian packages among "$@" that are not installed.
setup_missing_debs() {
    local pkg
    for pkg in "$@"; do
        dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q 'install ok installed' \
            || printf '%s ' "$pkg"
    done
}

need_build() {
    if ! command -v cargo >/dev/null 2>&1; then
        printf 'setup: cargo not found; install Rust (rustup, https://rustup.rs), then run this again\n' >&2
        exit 1
    fi
    # bindgen finds libclang by itself where the -dev package put it; a
    # machine without dpkg is trusted to have it (LIBCLANG_PATH).
    command -v dpkg-query >/dev/null 2>&1 || return 0
    local missing
    missing=$(setup_missing_debs libclang-dev)
    [ -z "$missing" ] || setup_apt_install "the driver's fmi crate generates its C bindings with bindgen, which needs libclang" $missing
}

need_browser() {
    local missing
    missing=$(setup_missing_debs chromium chromium-driver)
    [ -z "$missing" ] || setup_apt_install "the explorer's browser test drives headless Chromium" $missing
}

need_fmi_sim() {
    command -v fmi-sim >/dev/null 2>&1 && return 0
    setup_say "installing fmi-sim 0.7.0 with cargo install: rust-fmi's simulator, a third FMI importer for the tests (once per machine, about 2 minutes)"
    cargo install fmi-sim --version 0.7.0 --locked --quiet
}

need_venv() {
    if [ ! -x .venv/bin/python ]; then
        setup_say "creating .venv with the pinned Python packages of requirements.txt (fmpy, libcosimpy, scipy, ...; once per clone)"
        python3 -m venv .venv
    fi
    .venv/bin/python -m pip install --quiet --disable-pip-version-check -r requirements.txt
}
