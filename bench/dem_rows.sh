# Shared by the DEM study scripts (sourced): row LABEL OPTIONS... runs "$mixtool"
# "${common[@]}" OPTIONS (csv output), prints the label, %Gmm at each gyration and the wall time.
row() {
  local label=$1
  shift
  local t0 t1 out
  t0=$(date +%s.%N)
  out=$("$mixtool" "${common[@]}" "$@" 2>/dev/null | awk -F, 'NR > 1 { printf " %.2f", $2 }')
  t1=$(date +%s.%N)
  awk -v l="$label" -v o="$out" -v a="$t0" -v b="$t1" 'BEGIN { printf "%-26s%s   (%.0f s)\n", l, o, b - a }'
}
