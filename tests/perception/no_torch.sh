#!/usr/bin/env bash
# Only the VAE plugin links libtorch (perception/vae_plugin.h). Usage: no_torch.sh LAGRSIM PLUGIN
# BINARY... Fails when
#  1. a BINARY (lagrsim, test binaries linking lagr_perception) links libtorch or libc10, or the
#     PLUGIN does not (the self-check: the grep sees torch where it is);
#  2. `lagrsim --help` fails without the plugin;
#  3. train-vae or a vision experiment on VAE features, with the plugin missing or incompatible
#     ($LAGRSIM_VAE_PLUGIN), does not fail with a message naming the path, or writes its output.
set -euo pipefail
[ $# -ge 3 ] || { echo "usage: $0 LAGRSIM PLUGIN BINARY..." >&2; exit 2; }
bin=$1 plugin=$2
shift 2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
torch='lib(torch|c10)[a-z_]*\.so'

# ldd's output is captured first: `ldd | grep -q` under pipefail fails at random when grep exits
# early and ldd gets SIGPIPE.
plugin_libs=$(ldd "$plugin")
grep -qE "$torch" <<< "$plugin_libs" || fail "ldd $plugin lists no libtorch (the check sees nothing)"
for b in "$bin" "$@"; do
  bad=$(ldd "$b" | grep -E "$torch" || true)
  [ -z "$bad" ] || fail "$(basename "$b") links libtorch: $bad"
done

LAGRSIM_VAE_PLUGIN=$work/none.so "$bin" --help > /dev/null || fail "lagrsim --help needs the plugin"

mkdir -p "$work/s/logs/a" "$work/s/logs/b" "$work/s/logs/c"
echo model > "$work/s/m.model"
cat > "$work/s/suite.yaml" <<YAML
name: no-torch-test
seed: 1
locales:
  - {name: a, log: logs/a, role: train}
  - {name: b, log: logs/b, role: validation}
  - {name: c, log: logs/c, role: test}
vision: {features: vae, vae_model: m.model}
YAML
libm=$(ldd "$bin" | awk '$1 ~ /^libm\.so/ {print $3}')
[ -f "$libm" ] || fail "no libm in ldd $bin"
expect_refused() {  # PLUGIN_PATH MESSAGE COMMAND...
  local p=$1 msg=$2
  shift 2
  if LAGRSIM_VAE_PLUGIN=$p "$bin" "$@" --out "$work/out" > /dev/null 2> "$work/err"; then
    fail "$* ran with plugin $p"
  fi
  grep -qF "VAE features need the libtorch plugin: $p$msg" "$work/err" \
    || fail "$*: unclear error: $(cat "$work/err")"
  [ ! -e "$work/out" ] || fail "$* wrote $work/out"
  [ -z "$(find "$work" -maxdepth 1 -name '.out*')" ] || fail "$* left a temporary folder"
}
for cmd in "train-vae" "experiment floor" "experiment all"; do
  # shellcheck disable=SC2086
  expect_refused "$work/none.so" " not found" $cmd "$work/s/suite.yaml"
  # shellcheck disable=SC2086
  expect_refused "$libm" ": incompatible" $cmd "$work/s/suite.yaml"
done
echo "no torch: $(($# + 1)) binaries free of libtorch; missing and incompatible plugins refused"
