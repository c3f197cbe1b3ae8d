# Sourced by the MPI shell tests after MDP SRC WORK MPIRUN are set: skips (exit 77) under sanitizers
# or where mpirun is missing or cannot start two ranks; sets MPI (shared memory and loopback only, as
# root, more ranks than cores allowed), a fresh WORK and fail().
[ -n "$MPIRUN" ] || MPIRUN=$(command -v mpirun || true)
if [ -n "${MDP_SANITIZED:-}" ]; then echo "skip: sanitizer build (MDP_SANITIZED)"; exit 77; fi
if [ -z "$MPIRUN" ] || [ ! -x "$MPIRUN" ]; then echo "skip: no mpirun"; exit 77; fi
MPI="$MPIRUN --allow-run-as-root --oversubscribe --mca btl self,vader --mca oob_tcp_if_include lo \
  --mca btl_vader_single_copy_mechanism none"
if ! $MPI -np 2 true >/dev/null 2>&1; then echo "skip: mpirun cannot start two ranks here"; exit 77; fi
rm -rf "$WORK" && mkdir -p "$WORK" || exit 1
fail() { echo "FAIL: $*"; exit 1; }
