#!/usr/bin/env bash
# Installs what building and testing need, and only what is missing, so that
# `make play` and `make test` work on a fresh Debian machine (as root). Where it
# cannot install something it stops and says exactly what to install by hand.
#
#   scripts/ensure-tools.sh wasm      wasm32 target, wasm-pack, wasm-bindgen-cli, node, binaryen (npm)
#   scripts/ensure-tools.sh browser   the browser tests' engines: Chromium, Firefox ESR, WebKitGTK (with xvfb)
#   scripts/ensure-tools.sh npm       www/node_modules (npm ci) when missing or stale
#
# With no argument it does `wasm`. Several arguments may be given.
set -euo pipefail

# wasm-pack is pinned so every machine builds the package the same way.
WASM_PACK_VERSION=0.15.1
# Vite 8 needs Node 20.19 or newer.
NODE_MIN_MAJOR=20
NODE_MIN_MINOR=19
WASM_TARGET=wasm32-unknown-unknown
# Must match tools/package.json.
BINARYEN_VERSION=132

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
# The same PATH as the Makefile's: our wasm-opt first, then cargo-installed tools.
export PATH="$ROOT/tools/node_modules/.bin:${CARGO_HOME:-$HOME/.cargo}/bin:$PATH"

say() { printf '  %s\n' "$*"; }
installing() { printf '  installing %s...\n' "$*"; }
die() {
  printf '\nensure-tools: %s\n' "$1" >&2
  shift
  for line in "$@"; do printf '    %s\n' "$line" >&2; done
  exit 1
}

# Prints the version a command reports (the first x.y.z in `CMD --version`), or nothing.
version_of() {
  command -v "$1" >/dev/null 2>&1 || return 0
  "$1" --version 2>/dev/null | grep -oE '[0-9]+\.[0-9]+\.[0-9]+' | head -n 1 || true
}

# apt_install WHAT PACKAGE...
apt_install() {
  local what=$1
  shift
  [ "$(id -u)" -eq 0 ] || die "not root, so cannot install $what. Install by hand:" "sudo apt-get install -y $*"
  command -v apt-get >/dev/null 2>&1 ||
    die "no apt-get, so cannot install $what. Install by hand with your system's package manager: $*"
  installing "$what (apt-get)"
  # A fresh machine's package lists are empty or stale.
  DEBIAN_FRONTEND=noninteractive apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "$@" </dev/null
}

require_cargo() {
  command -v cargo >/dev/null 2>&1 && command -v rustc >/dev/null 2>&1 ||
    die "no cargo/rustc on PATH. Install the Rust toolchain by hand with rustup (the installer on the" \
      "Rust website), run \`rustup default stable\`, put ~/.cargo/bin on PATH, then re-run."
}

ensure_wasm_target() {
  local sysroot
  sysroot="$(rustc --print sysroot)"
  if [ -d "$sysroot/lib/rustlib/$WASM_TARGET" ]; then
    say "found Rust target $WASM_TARGET"
    return
  fi
  command -v rustup >/dev/null 2>&1 ||
    die "the Rust toolchain at $sysroot has no $WASM_TARGET standard library and there is no rustup to add it." \
      "Install a toolchain through rustup, then: rustup target add $WASM_TARGET"
  installing "Rust target $WASM_TARGET (rustup target add)"
  rustup target add "$WASM_TARGET"
}

# wasm-pack and wasm-bindgen-cli are built from source, most of a new
# machine's set-up. When both are missing they build side by side, since each
# alone leaves a core idle much of the time, each into its own log (printed if
# it fails), and below full optimisation, which builds them faster: what they
# write does not depend on how they were optimised. wasm-bindgen at opt-level
# 1 (it rewrites the whole .wasm); wasm-pack, which only runs the other
# tools, at 0. Of wasm-bindgen-cli's commands only the two wasm-pack runs.
INSTALL_PIDS=()
INSTALL_LOGS=()
cargo_install_in_background() {
  local name=$1 opt_level=$2 log="$ROOT/target/install-${1%% *}.log"
  shift 2
  mkdir -p "$ROOT/target"
  installing "$name (cargo install; log: ${log#"$ROOT"/})"
  (export CARGO_PROFILE_RELEASE_OPT_LEVEL=$opt_level; "$@") >"$log" 2>&1 &
  INSTALL_PIDS+=($!)
  INSTALL_LOGS+=("$log")
}

wait_for_installs() {
  local i failed=0
  for i in "${!INSTALL_PIDS[@]}"; do
    if ! wait "${INSTALL_PIDS[$i]}"; then
      printf '\n--- %s ---\n' "${INSTALL_LOGS[$i]}" >&2
      tail -n 40 "${INSTALL_LOGS[$i]}" >&2
      failed=1
    fi
  done
  [ "$failed" -eq 0 ] || die "cargo install failed (its log's end is above)."
}

install_wasm_pack() {
  cargo install wasm-pack --version "=$WASM_PACK_VERSION" --locked
}

# --locked first, for the exact dependency set upstream shipped. That lock
# file can name a version the registry no longer serves (webpki-roots 1.0.11
# for 0.2.130), and then only freshly resolved dependencies install at all.
install_wasm_bindgen() {
  cargo install wasm-bindgen-cli --version "=$1" --locked --bin wasm-bindgen --bin wasm-bindgen-test-runner || {
    echo "the locked install failed; retrying with freshly resolved dependencies"
    cargo install wasm-bindgen-cli --version "=$1" --bin wasm-bindgen --bin wasm-bindgen-test-runner
  }
}

# wasm-pack uses a wasm-bindgen found on PATH only if its version equals the
# wasm-bindgen crate in Cargo.lock; otherwise it tries to download one, which
# fails on a machine that reaches only package registries.
wasm_bindgen_lock_version() {
  [ -f "$ROOT/Cargo.lock" ] || (cd "$ROOT" && cargo generate-lockfile --quiet)
  awk '
    /^\[\[package\]\]/ { in_wb = 0 }
    /^name = "wasm-bindgen"$/ { in_wb = 1 }
    in_wb && /^version = / { gsub(/"/, "", $3); print $3; exit }
  ' "$ROOT/Cargo.lock"
}

ensure_wasm_pack_and_bindgen() {
  local want have runner
  want="$(wasm_bindgen_lock_version)"
  [ -n "$want" ] || die "Cargo.lock names no wasm-bindgen package; is wasm-bindgen a dependency in Cargo.toml?"

  have="$(version_of wasm-pack)"
  if [ "$have" = "$WASM_PACK_VERSION" ]; then
    say "found wasm-pack $have"
  else
    [ -z "$have" ] || say "found wasm-pack $have, but this project pins $WASM_PACK_VERSION"
    cargo_install_in_background "wasm-pack $WASM_PACK_VERSION" 0 install_wasm_pack
  fi
  have="$(version_of wasm-bindgen)"
  runner="$(version_of wasm-bindgen-test-runner)"
  if [ "$have" = "$want" ] && [ "$runner" = "$want" ]; then
    say "found wasm-bindgen-cli $have (matches Cargo.lock)"
  else
    [ -z "$have" ] || say "found wasm-bindgen $have, but Cargo.lock has $want"
    cargo_install_in_background "wasm-bindgen-cli $want" 1 install_wasm_bindgen "$want"
  fi
  [ ${#INSTALL_PIDS[@]} -eq 0 ] && return
  wait_for_installs

  have="$(version_of wasm-pack)"
  [ "$have" = "$WASM_PACK_VERSION" ] ||
    die "installed wasm-pack $WASM_PACK_VERSION, but \`wasm-pack\` on PATH is ${have:-missing} ($(command -v wasm-pack || true))." \
      "Put ${CARGO_HOME:-$HOME/.cargo}/bin first on PATH or remove the other wasm-pack."
  have="$(version_of wasm-bindgen)"
  [ "$have" = "$want" ] ||
    die "installed wasm-bindgen-cli $want, but \`wasm-bindgen\` on PATH is ${have:-missing} ($(command -v wasm-bindgen || true))." \
      "Put ${CARGO_HOME:-$HOME/.cargo}/bin first on PATH or remove the other wasm-bindgen."
}

# Debian 12's binaryen (108) predates externref: its wasm-opt rewrites
# wasm-bindgen's externref table into one that no engine accepts, so the
# package fails at load. npm's binaryen (tools/package.json) is current.
ensure_binaryen() {
  npm_ci_if_stale "$ROOT/tools" "binaryen $BINARYEN_VERSION for wasm-opt"
  local have
  have="$("$ROOT/tools/node_modules/.bin/wasm-opt" --version)"
  [[ "$have" == "wasm-opt version $BINARYEN_VERSION "* ]] ||
    die "tools/node_modules has '$have', expected binaryen $BINARYEN_VERSION; update tools/package.json and its lock file together."
  say "using $have from tools/node_modules/.bin"
}

# npm_ci_if_stale DIR WHAT: `npm ci` in DIR unless DIR/node_modules is at
# least as new as DIR/package-lock.json (npm rewrites node_modules/.package-lock.json
# on every install, so its time stamp tells).
npm_ci_if_stale() {
  local dir=$1 what=$2
  [ -f "$dir/package-lock.json" ] ||
    die "${dir#"$ROOT"/}/package-lock.json is missing; npm ci needs it. Run \`npm --prefix ${dir#"$ROOT"/} install\` and commit the lock file."
  if [ -f "$dir/node_modules/.package-lock.json" ] &&
    [ ! "$dir/package-lock.json" -nt "$dir/node_modules/.package-lock.json" ]; then
    say "found ${dir#"$ROOT"/}/node_modules (up to date with package-lock.json)"
    return
  fi
  installing "$what (npm ci in ${dir#"$ROOT"/}/)"
  npm --prefix "$dir" ci --no-audit --no-fund
}

ensure_node() {
  local v major minor
  v="$(version_of node)"
  [ -n "$v" ] && command -v npm >/dev/null 2>&1 ||
    die "no node/npm on PATH. Install Node.js $NODE_MIN_MAJOR.$NODE_MIN_MINOR or newer with npm by hand" \
      "(Debian 12's own nodejs package is too old for Vite 8)."
  IFS=. read -r major minor _ <<<"$v"
  if [ "$major" -lt "$NODE_MIN_MAJOR" ] || { [ "$major" -eq "$NODE_MIN_MAJOR" ] && [ "$minor" -lt "$NODE_MIN_MINOR" ]; }; then
    die "Node.js $v is too old: Vite 8 needs $NODE_MIN_MAJOR.$NODE_MIN_MINOR or newer. Install a newer Node.js by hand."
  fi
  say "found node $v, npm $(npm --version)"
}

# The three engines the browser tests run in, from Debian, since Playwright's
# and Puppeteer's own browser downloads cannot be fetched here: Chromium
# (driven by playwright-core), Firefox ESR (puppeteer-core over WebDriver
# BiDi) and WebKitGTK (its WebKitWebDriver drives the MiniBrowser that
# libwebkit2gtk-4.1-0 ships, on a virtual display from xvfb-run). No locale
# package is needed: WebKitGTK takes navigator.language from LANG itself.
ensure_browser() {
  local missing=() command package
  for pair in chromium:chromium chromedriver:chromium-driver firefox-esr:firefox-esr \
    WebKitWebDriver:webkit2gtk-driver xvfb-run:xvfb; do
    command=${pair%%:*}
    package=${pair#*:}
    command -v "$command" >/dev/null 2>&1 || missing+=("$package")
  done
  if [ ${#missing[@]} -eq 0 ]; then
    say "found $(chromium --version 2>/dev/null | head -n 1), $(firefox-esr --version 2>/dev/null | head -n 1), WebKitWebDriver, xvfb-run"
    return
  fi
  apt_install "${missing[*]}" "${missing[@]}"
}

ensure_npm_packages() {
  ensure_node
  npm_ci_if_stale "$ROOT/www" "the web app's Node packages"
}

[ $# -gt 0 ] || set -- wasm
for part in "$@"; do
  case "$part" in
    wasm)
      printf 'Checking the Rust/wasm tools...\n'
      require_cargo
      ensure_wasm_target
      ensure_wasm_pack_and_bindgen
      # `wasm-pack test --node` runs the wasm tests in Node, and wasm-opt is a Node program.
      ensure_node
      ensure_binaryen
      ;;
    browser)
      printf 'Checking the browsers for browser tests...\n'
      ensure_browser
      ;;
    npm)
      printf 'Checking the Node packages of www/...\n'
      ensure_npm_packages
      ;;
    *) die "unknown part '$part'; accepted: wasm, browser, npm" ;;
  esac
done
