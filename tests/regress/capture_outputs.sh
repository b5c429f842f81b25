#!/usr/bin/env bash
# Captures the output of the subcommands a refactor touches, on every shipped dataset they
# read, in every format, with stderr and the exit status, into OUTDIR (one file per run).
# Compare two builds: capture_outputs.sh OLD_MIXTOOL /tmp/before; capture_outputs.sh
# NEW_MIXTOOL /tmp/after; diff -r /tmp/before /tmp/after (figures are compared as files).
# Usage: capture_outputs.sh MIXTOOL OUTDIR   (run from the source directory)
set -u
mixtool=$(realpath "$1"); out=$2
rm -rf "$out"; mkdir -p "$out"
src=$(pwd)
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
ln -s "$src/datasets" "$work/datasets"; cp -r "$src/tests/data" "$work/testdata"
cd "$work"
n=0
run() {  # run NAME ARGS...: every format
  local name=$1; shift
  for f in text csv json md tex; do
    local fmt=(); [ $f != text ] && fmt=(--format $f)
    local o="$out/$name.$f"
    "$mixtool" "$@" "${fmt[@]}" >"$o" 2>"$o.err"; echo "exit $?" >>"$o.err"
    n=$((n + 1))
  done
}
d=datasets
# gradation
for g in sp5_gradations stockpile_gradations indiana_sp5_mix_design; do
  run gradation_$g gradation $d/$g.csv
  run gradation_${g}_nmas gradation $d/$g.csv --nmas 12.5 --nmps 9.5
  run gradation_${g}_film gradation $d/$g.csv --pbe 5.2 --gb 1.03 --pb 5.7
done
run gradation_fig gradation $d/sp5_gradations.csv --figure fig/sp5 --figure-format svg
run gradation_badgroup gradation $d/sp5_gradations.csv --group sieve_mm
run gradation_badnmps gradation $d/sp5_gradations.csv --nmps 2
run gradation_badpbe gradation $d/sp5_gradations.csv --pbe 5 --gb 0
run gradation_pbe_nogb gradation $d/sp5_gradations.csv --pbe 5
run gradation_badnmas gradation $d/sp5_gradations.csv --nmas 7
# blend
run blend_given blend $d/stockpile_gradations.csv --proportions 11,12,39,38
run blend_target blend $d/stockpile_gradations.csv --target $d/indiana_sp5_mix_design.csv --proportions 11,12,39,38
run blend_target_sp5 blend $d/stockpile_gradations.csv --target $d/sp5_gradations.csv --target-group rep_sp5
run blend_band blend $d/stockpile_gradations.csv --band --nmas 12.5
run blend_band95 blend $d/stockpile_gradations.csv --band --nmas 9.5 --bounds rock_fines:10:50
run blend_weights blend $d/stockpile_gradations.csv --target $d/indiana_sp5_mix_design.csv --weights 0.075:5,4.75:2
run blend_badsum blend $d/stockpile_gradations.csv --proportions 11,12,39,30
run blend_badcount blend $d/stockpile_gradations.csv --proportions 50,50
run blend_nothing blend $d/stockpile_gradations.csv
run blend_both blend $d/stockpile_gradations.csv --band --nmas 9.5 --target $d/sp5_gradations.csv
run blend_band_nonmas blend $d/stockpile_gradations.csv --band
run blend_twotargets blend $d/stockpile_gradations.csv --target $d/sp5_gradations.csv
run blend_notarget blend $d/stockpile_gradations.csv --target $d/sp5_gradations.csv --target-group nope
run blend_badweights blend $d/stockpile_gradations.csv --target $d/indiana_sp5_mix_design.csv --weights 7:2
run blend_badweights2 blend $d/stockpile_gradations.csv --target $d/indiana_sp5_mix_design.csv --weights 4.75
run blend_badbounds blend $d/stockpile_gradations.csv --band --nmas 9.5 --bounds nope:1:2
run blend_badbounds2 blend $d/stockpile_gradations.csv --band --nmas 9.5 --bounds rock_fines:60:50
run blend_bounds_given blend $d/stockpile_gradations.csv --target $d/indiana_sp5_mix_design.csv --bounds natural_sand:20: --proportions 11,12,39,38
# volumetrics
for v in volumetrics_rep_sp5 volumetrics_rg3 volumetrics_sp5 indiana_sp5_designs mixtures; do
  run vol_$v volumetrics $d/$v.csv
  run vol_${v}_skip volumetrics $d/$v.csv --skip-invalid --p200 2.5 --nmas 9.5 --traffic 5
  run vol_${v}_rows volumetrics $d/$v.csv --skip-invalid --layout rows --target-va 4 --gb 1.03 --gsb 2.7
  run vol_${v}_gmm volumetrics $d/$v.csv --skip-invalid --gse-source gmm
done
run vol_badgb volumetrics $d/volumetrics_rep_sp5.csv --gb 5
run vol_badtraffic volumetrics $d/volumetrics_rep_sp5.csv --traffic -1
# mastercurve
run mc_default mastercurve $d/estar_diametral.csv --tref 6
for s in free polynomial wlf arrhenius kaelble; do
  run mc_$s mastercurve $d/estar_diametral.csv --tref 6 --shift $s --residuals
done
run mc_richards mastercurve $d/estar_diametral.csv --tref 6 --model richards --mix B34,B44
run mc_tref_m12 mastercurve $d/estar_diametral.csv --tref -12 --shift kaelble
run mc_free_bad mastercurve $d/estar_diametral.csv --tref 10 --shift free
run mc_notref mastercurve $d/estar_diametral.csv
run mc_save mastercurve $d/estar_diametral.csv --tref 6 --mix B34,RG3 --save fit.json
cp fit.json "$out/mc_saved_fit.json"
run mc_predict mastercurve fit.json --predict 6,10 --predict 20,1 --predict -12,0.1
run mc_predict_csv mastercurve $d/estar_diametral.csv --tref 6 --mix A44 --predict 10,5
for s in free wlf arrhenius; do
  "$mixtool" mastercurve $d/estar_diametral.csv --tref 6 --mix B34,A44 --shift $s --save fit_$s.json >/dev/null 2>&1
  cp fit_$s.json "$out/mc_saved_fit_$s.json"
  run mc_predict_$s mastercurve fit_$s.json --predict 6,10 --predict 0,1
done
run mc_predict_untested mastercurve fit_free.json --predict 10,1
run mc_predict_far mastercurve fit.json --predict 1e308,10
sed 's/"dof": [0-9]*/"dof": 0/' fit.json > badfit.json
run mc_badfit mastercurve badfit.json --predict 6,10
run mc_figures mastercurve $d/estar_diametral.csv --tref 6 --mix B34 --figures figs --figure-format svg
# compaction (library messages)
run comp_nogmm compaction $d/compaction_loose_mixes.csv --no-figure
run comp_nomass compaction $d/compaction_loose_mixes.csv --gmm 2.431 --no-figure
run comp_sp5 compaction $d/compaction_loose_mixes.csv --specimen SP5-1,SP5-2 --gmm 2.431 --gmb-final SP5-1=2.358,SP5-2=2.354 --mass-g 4800 --ndes 50 --traffic-esals 0.2 --no-figure
run comp_rep compaction $d/compaction_rep_sp5.csv --gmm 2.504 --mass-g 4800 --model all --no-figure
# dem (gradation reader)
run dem_small dem predict --gradation $d/sp5_gradations.csv --blend rep_sp5 --pb 5.7 --gsb 2.72 --gb 1.03 --gmm 2.504 --gyrations 3 --particles 40 --replicates 1
run dem_noblend dem predict --gradation $d/sp5_gradations.csv --pb 5.7 --gsb 2.72 --gb 1.03 --gmm 2.504 --gyrations 3 --particles 40 --replicates 1
run dem_badblend dem predict --gradation $d/sp5_gradations.csv --blend nope --pb 5.7 --gsb 2.72 --gb 1.03 --gmm 2.504 --gyrations 3 --particles 40 --replicates 1
run dem_indiana dem predict --gradation $d/indiana_sp5_mix_design.csv --pb 6 --gsb 2.692 --gb 1.03 --gmm 2.537 --gyrations 3 --particles 40 --replicates 1
# every subcommand with its defaults on every shipped CSV file (most of these are errors:
# a file the command cannot read says why), then the commands that read no single table
cp -r "$src/examples" "$work/examples"
for csv in datasets/*.csv examples/*/*.csv; do
  b=$(echo "${csv%.csv}" | tr / _)
  for c in gradation blend volumetrics anova tukey pearson mastercurve; do run all_${c}_$b $c "$csv"; done
  run all_compaction_$b compaction "$csv" --no-figure
done
for c in gradation blend volumetrics anova tukey pearson mastercurve compaction design; do
  run missing_$c $c nope.csv --nmas 12.5 --gb 1.03 --pb 5 --gse 2.8
done
run badcol_anova anova $d/anova_published.csv --group nope
run badcol_anova_value anova $d/anova_published.csv --value nope
run badcol_tukey tukey $d/anova_published.csv --value nope
run badcol_pearson pearson $d/correlation_published.csv --columns nope
run badcol_gradation gradation $d/sp5_gradations.csv --group nope
run badcol_blend blend $d/stockpile_gradations.csv --group nope --proportions 11,12,39,38
run badcol_compaction compaction $d/compaction_loose_mixes.csv --specimen nope --gmm 2.431 --no-figure
run badcol_mastercurve mastercurve $d/estar_diametral.csv --tref 6 --mix nope
run design_small design examples/design/stockpiles.csv --nmas 12.5 --gb 1.03 --pb 3,8 --gse 2.85 --candidates 2 \
  --particles 40 --ninitial 2 --ndesign 5 --nmax 8 --target-va 20
run design_nova design examples/design/stockpiles.csv --nmas 12.5 --gb 1.03 --pb 5,5.5 --gse 2.85 --candidates 2 \
  --particles 40 --ninitial 2 --ndesign 5 --nmax 8
run design_badgse design examples/design/stockpiles.csv --nmas 12.5 --gb 1.03 --pb 5,5.5 --gse 2.75 --candidates 2 \
  --particles 40 --ninitial 2 --ndesign 5 --nmax 8
sed -i -E '/ done \([0-9.]+ s\); /d' "$out"/design_*.err
# report (the dem study takes minutes: left out) and init
"$mixtool" report datasets -o rep_umn --only statistics,mix-design,compaction,mastercurves --no-png \
  >"$out/report_umn.out" 2>"$out/report_umn.err"; echo "exit $?" >>"$out/report_umn.err"
"$mixtool" report examples/lab-project -o rep_lab --no-png >"$out/report_lab.out" 2>"$out/report_lab.err"
echo "exit $?" >>"$out/report_lab.err"
"$mixtool" report nope.toml >"$out/report_missing.out" 2>"$out/report_missing.err"; echo "exit $?" >>"$out/report_missing.err"
rm -f examples/lab-project/mixtool.toml
"$mixtool" init examples/lab-project >"$out/init_lab.out" 2>"$out/init_lab.err"; echo "exit $?" >>"$out/init_lab.err"
cp examples/lab-project/mixtool.toml "$out/init_lab.toml"
n=$((n + 6))
for f in fig/* figs/* rep_umn/*/* rep_umn/*.* rep_lab/*/* rep_lab/*.*; do
  [ -f "$f" ] && cp "$f" "$out/file_$(echo "$f" | tr / _)"
done
# wall times are not outputs
sed -i -E 's/wall time [0-9.]+ s/wall time X s/; s/own times summed: [0-9.]+ s/own times summed: X s/; s/"wall_seconds": [0-9.e+-]+/"wall_seconds": X/' "$out"/dem_* 2>/dev/null
# nor are the report's build commit and date
sed -i -E 's#\(commit [^)]*\)(</strong>)? on [0-9-]+ [0-9:]+ UTC#(commit X)\1 on DATE UTC#' "$out"/file_rep_* 2>/dev/null
echo "$n runs into $out"
