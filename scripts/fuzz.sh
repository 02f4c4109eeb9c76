#!/usr/bin/env bash
# Builds the libFuzzer target fuzz/fuzz_load.cpp with clang (-fsanitize=fuzzer,address,undefined)
# in build-fuzz/ and runs it for FUZZ_SECONDS (default 60), seeded with the real models in
# ../shared/data/gltf (small ones, buffers embedded as data URIs or packed as .glb), the small
# STEP/IGES/BREP files of Debian's occt-misc (/usr/share/opencascade/data, when installed) and the
# malformed corpus tests/data/bad (its CAD files included). New interesting inputs go to build-fuzz/corpus (kept between
# runs, not committed). A crash, leak, time-out (> 10 s) or out-of-memory (> 2 GB) input is
# copied to tests/data/bad/fuzz-<kind>-<sha1 prefix>.<ext> and the script exits 1: fix the
# loader, then list the file in FUZZ_FOUND in scripts/make_bad_corpus.py with the words its
# error must contain so that test_bad_corpus keeps checking it.
# Needs: clang and libclang-rt-14-dev (Debian 12), plus the project's build dependencies.
# Usage: scripts/fuzz.sh [SECONDS]   (env: FUZZ_SECONDS, FUZZ_JOBS (default 1), FUZZ_BUILD)
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$PWD
SECONDS_TO_RUN=${1:-${FUZZ_SECONDS:-60}}
BUILD=${FUZZ_BUILD:-$ROOT/build-fuzz}
SHARED=${OFS_SHARED_DIR:-$ROOT/../shared}
JOBS=${FUZZ_JOBS:-1}

if ! command -v clang++ >/dev/null; then
  echo "fuzz.sh: clang++ not found (Debian 12: apt-get install clang libclang-rt-14-dev)" >&2
  exit 2
fi
if [ ! -f "$BUILD/CMakeCache.txt" ]; then
  CC=clang CXX=clang++ cmake -S fuzz -B "$BUILD" -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
fi
cmake --build "$BUILD" -j"${JOBS_BUILD:-2}" --target fuzz_load >/dev/null

SEEDS=$BUILD/seeds
CORPUS=$BUILD/corpus
ARTIFACTS=$BUILD/artifacts
rm -rf "$SEEDS" "$ARTIFACTS"
mkdir -p "$SEEDS" "$CORPUS" "$ARTIFACTS"
# Seeds: the bad corpus (scene files only), and the small real models made self-contained.
find tests/data/bad -maxdepth 1 -type f ! -name '*.bin' ! -name EXPECTED.tsv -exec cp {} "$SEEDS/" \;
python3 - "$SHARED/data/gltf" "$SEEDS" <<'PY'
import base64, json, os, struct, sys
src, out = sys.argv[1], sys.argv[2]
LIMIT = 300_000
for root, _, files in os.walk(src):
    for f in files:
        p = os.path.join(root, f)
        if f.endswith(".glb") and os.path.getsize(p) <= LIMIT:
            open(os.path.join(out, "model-" + f), "wb").write(open(p, "rb").read())
        if not f.endswith(".gltf"):
            continue
        doc = json.load(open(p))
        bufs = doc.get("buffers", [])
        data = [open(os.path.join(root, b["uri"]), "rb").read() for b in bufs if "uri" in b and not b["uri"].startswith("data:")]
        if len(data) != len(bufs) or sum(len(d) for d in data) * 4 // 3 > LIMIT:
            continue
        stem = os.path.splitext(f)[0]
        emb = json.loads(json.dumps(doc))
        for b, d in zip(emb["buffers"], data):
            b["uri"] = "data:application/octet-stream;base64," + base64.b64encode(d).decode()
        open(os.path.join(out, "model-%s.gltf" % stem), "w").write(json.dumps(emb))
        if len(bufs) == 1:  # the same model as a .glb with a BIN chunk
            glb = json.loads(json.dumps(doc))
            del glb["buffers"][0]["uri"]
            j = json.dumps(glb).encode(); j += b" " * (-len(j) % 4)
            b = data[0] + b"\0" * (-len(data[0]) % 4)
            body = struct.pack("<2I", len(j), 0x4E4F534A) + j + struct.pack("<2I", len(b), 0x004E4942) + b
            open(os.path.join(out, "model-%s.glb" % stem), "wb").write(b"glTF" + struct.pack("<2I", 2, 12 + len(body)) + body)
PY
# Real CAD files (not in the repository: Debian's occt-misc), the small ones.
OCCT_DATA=${OCCT_DATA:-/usr/share/opencascade/data}
if [ -d "$OCCT_DATA" ]; then
  find "$OCCT_DATA" -type f \( -name '*.step' -o -name '*.stp' -o -name '*.iges' -o -name '*.igs' -o -name '*.brep' \) \
    -size -128k -exec sh -c 'cp "$1" "$2/cad-$(basename "$1")"' _ {} "$SEEDS" \;
fi
echo "fuzz.sh: $(ls "$SEEDS" | wc -l) seeds, running for ${SECONDS_TO_RUN}s"

export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:allocator_may_return_null=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
set +e
"$BUILD/fuzz_load" "$CORPUS" "$SEEDS" -dict=fuzz/gltf.dict -max_total_time="$SECONDS_TO_RUN" \
  -max_len=131072 -timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=2048 $([ "$JOBS" -gt 1 ] && echo "-jobs=$JOBS -workers=$JOBS") \
  -artifact_prefix="$ARTIFACTS/" -print_final_stats=1 2>&1 | tail -n 40 | tee "$BUILD/fuzz.log"
status=${PIPESTATUS[0]}
set -e
found=0
for a in "$ARTIFACTS"/*; do
  [ -f "$a" ] || continue
  kind=$(basename "$a" | cut -d- -f1)
  ext=$(python3 -c "
import sys; d=open(sys.argv[1],'rb').read()
s=d.lstrip(b' \t\r\n')
print('.glb' if d[:4]==b'glTF' else '.gltf' if s[:1]==b'{' else '.ply' if d[:3]==b'ply' else '.step' if s[:12]==b'ISO-10303-21' else '.brep' if d[:19]==b'DBRep_DrawableShape' or d[:16]==b'CASCADE Topology' else '.igs' if len(d)>73 and d[72:73] in (b'S',b'G') and b'\n' not in d[:72] else '.off' if b'OFF' in d[:18] else '.stl' if s[:5]==b'solid' else '.obj' if s[:1] in (b'v',b'f',b'#',b'o',b'g') else '.stl')" "$a")
  dest="tests/data/bad/fuzz-$kind-$(sha1sum "$a" | cut -c1-12)$ext"
  cp "$a" "$dest"
  echo "fuzz.sh: $kind input saved as $dest" >&2
  found=1
done
if [ "$found" = 1 ] || [ "$status" != 0 ]; then
  echo "fuzz.sh: FAILED (libFuzzer status $status); see $BUILD/fuzz.log" >&2
  exit 1
fi
echo "fuzz.sh: no crashes in ${SECONDS_TO_RUN}s"
