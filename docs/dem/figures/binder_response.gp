set terminal svg size 760,500 font "sans,12"
set output "binder_response.svg"
set xlabel "Pb − design Pb, % of mix"
set ylabel "Predicted %Gmm at N_{design} = 50 (mean ± SE)"
set key outside bottom center horizontal maxrows 3 font "sans,10"
set grid
set xrange [-0.85:0.85]
# target band of issue 22: 0.8 and 1.6 %Gmm per 0.5 % Pb through the design point
lo(x, y) = abs(x) <= 0.75 ? y + 0.8 * x / 0.5 : 1/0
hi(x, y) = abs(x) <= 0.75 ? y + 1.6 * x / 0.5 : 1/0
set samples 200
plot "binder_response_composition.dat" using ($2 - 6.0):(strcol(1) eq "cat3" ? $4 : 1/0):6 with yerrorlines lc 1 dt 4 lw 2 title "Cat 3 N50, composition law", \
     "binder_response_composition.dat" using ($2 - 5.7):(strcol(1) eq "rep_sp5" ? $4 : 1/0):6 with yerrorlines lc 2 dt 4 lw 2 title "Rep. SP5, composition law", \
     "binder_response_cpm.dat" using ($2 - 5.7):(strcol(1) eq "rep_sp5" ? $4 : 1/0):6 with yerrorlines lc 2 dt 5 lw 2 title "Rep. SP5, cpm law", \
     "binder_response_default.dat" using ($2 - 6.0):(strcol(1) eq "cat3" ? $4 : 1/0):6 with yerrorlines lc 1 dt 1 lw 2 title "Cat 3 N50, default law", \
     "binder_response_default.dat" using ($2 - 5.7):(strcol(1) eq "rep_sp5" ? $4 : 1/0):6 with yerrorlines lc 2 dt 1 lw 2 title "Rep. SP5, default law", \
     lo(x, 93.753) lc 1 dt 3 title "0.8–1.6 %Gmm per 0.5 % Pb", hi(x, 93.753) lc 1 dt 3 notitle, lo(x, 95.496) lc 2 dt 3 notitle, hi(x, 95.496) lc 2 dt 3 notitle
