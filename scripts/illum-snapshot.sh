# Sourced by the peer-comparison scripts: `snapshot_illum OUT [EXTRA...]`
# writes OUT/meta.txt (date, commit, uncommitted files, the binary's mtime
# and hash, then each EXTRA line), shows it, and runs a copy of $ILLUM from
# then on, so that a rebuild during a long run does not mix two binaries.
snapshot_illum() {
  local out=$1
  shift
  {
    echo "date: $(date -u '+%Y-%m-%d %H:%M:%S UTC')"
    echo "commit: $(git log --oneline -1 2>/dev/null | cut -c1-100 || echo "?")"
    echo "uncommitted: $(git status --porcelain -- crates 2>/dev/null | grep -c . || true) files under crates/"
    echo "illum: $ILLUM, mtime $(date -u -r "$ILLUM" '+%Y-%m-%d %H:%M:%S UTC'), sha256 $(sha256sum "$ILLUM" | cut -c1-16)"
    for line in "$@"; do echo "$line"; done
  } > "$out/meta.txt"
  cat "$out/meta.txt" >&2
  cp "$ILLUM" "$out/illum.snapshot"
  trap "rm -f '$out/illum.snapshot'" EXIT
  ILLUM="$out/illum.snapshot"
}
