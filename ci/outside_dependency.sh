#!/usr/bin/env bash
# The README's dependency snippet works as written outside the repository: a throw-away crate
# whose Cargo.toml is the README's `[dependencies]` block (the git URL replaced by this clone,
# file://, HEAD) builds and runs the README's code block that follows it.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
readme="$root/README.md"

work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

# the first ```toml block with a git dependency, and the ```rust block right after it
python3 - "$readme" "$work" <<'PY'
import re, sys
text = open(sys.argv[1], encoding="utf-8").read()
m = re.search(r"```toml\n(\[dependencies\]\n[^`]*?git = [^`]*?)```\s*```rust\n(.*?)```", text, re.S)
if not m:
    sys.exit("README.md: no ```toml block with a git dependency followed by a ```rust block")
open(sys.argv[2] + "/deps.toml", "w", encoding="utf-8").write(m.group(1))
open(sys.argv[2] + "/code.rs", "w", encoding="utf-8").write(m.group(2))
PY
deps="$(cat "$work/deps.toml")"

# the README names the repository of the workspace manifest
repo_url="$(sed -n 's/^repository = "\(.*\)"$/\1/p' "$root/Cargo.toml")"
if ! grep -qF "git = \"$repo_url\"" <<<"$deps"; then
  echo "README dependency snippet does not use the workspace repository URL $repo_url"; exit 1
fi

# a clone of the committed HEAD (what a user gets from the repository)
git clone -q "$root" "$work/clone"
rev="$(git -C "$root" rev-parse HEAD)"
mkdir -p "$work/user/src"
{
  printf '[package]\nname = "outside-user"\nversion = "0.0.0"\nedition = "2024"\npublish = false\n\n'
  printf '%s' "${deps//$repo_url/file://$work/clone\", rev = \"$rev}"
  printf '\n\n[workspace]\n'
} >"$work/user/Cargo.toml"
# the code block as a program: doctest lines starting with `# ` are part of the code
{
  printf 'fn main() {\n    let run = || {\n'
  sed -e 's/^# //' -e 's/^/        /' "$work/code.rs"
  printf '    };\n    run().expect("the README example returns Ok");\n}\n'
} >"$work/user/src/main.rs"
echo "--- $work/user/Cargo.toml"
cat "$work/user/Cargo.toml"
(cd "$work/user" && CARGO_TARGET_DIR="$work/target" cargo run -q)
echo "outside dependency: README snippet builds and runs"
