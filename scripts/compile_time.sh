#!/usr/bin/env bash
# Release compile time of one model's generated code on its own: copies the
# generated module out of OUT_DIR into a scratch crate that depends only on
# biomotion-runtime and nalgebra, builds the dependencies once, then times a
# rebuild of the generated code alone.
#   usage: scripts/compile_time.sh nlink10 [nlink20 ...]   (after `cargo build --release`)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
scratch=${TMPDIR:-/tmp}/biomotion-compile-time
for model in "$@"; do
  # the build script's newest output of this model
  out=$(dirname "$(dirname "$(ls -t "$root"/target/release/build/biomotion-*/out/models/"$model".rs | head -1)")")
  rm -rf "$scratch" && mkdir -p "$scratch/src/models"
  cp "$out/models/$model.rs" "$out/models/$model.equations.txt" "$out/models/$model.equations.tex" "$out/models/$model.seconds" "$scratch/src/models/"
  sed -i 's|concat!(env!("OUT_DIR"), "/models/|concat!(env!("CARGO_MANIFEST_DIR"), "/src/models/|g' "$scratch/src/models/$model.rs"
  cat > "$scratch/Cargo.toml" <<TOML
[package]
name = "compile-time"
version = "0.0.0"
edition = "2021"
[dependencies]
biomotion-runtime = { path = "$root/runtime" }
nalgebra = "0.35"
[profile.release]
codegen-units = 16
TOML
  echo "pub mod model { include!(\"models/$model.rs\"); }" > "$scratch/src/lib.rs"
  (cd "$scratch" && CARGO_TARGET_DIR="$scratch/target" cargo build --release -q 2>/dev/null || true)
  touch "$scratch/src/lib.rs"
  start=$(date +%s.%N)
  (cd "$scratch" && CARGO_TARGET_DIR="$scratch/target" cargo build --release -q)
  end=$(date +%s.%N)
  bytes=$(wc -c < "$out/models/$model.rs")
  printf '%s: %s bytes of generated Rust, release build %.1f s\n' "$model" "$bytes" "$(echo "$end - $start" | bc)"
done
