# gnuplot script written by mixtool; data in anova_bbr_strength_failure_strength__12_letters.dat
# Render another format with: gnuplot -e "outfile='name.png'" this.gp
if (!exists("outfile")) outfile = 'anova_bbr_strength_failure_strength__12_letters.svg'
ext = outfile[strlen(outfile)-2:strlen(outfile)]
if (ext eq "png") {
  set terminal pngcairo size 800,560 enhanced font "Sans,11"
} else { if (ext eq "pdf") {
  set terminal pdfcairo size 8in,5.6in enhanced font "Sans,9"
} else {
  set terminal svg size 800,560 enhanced font "Sans,12" background "white"
} }
set output outfile
set encoding utf8
set title 'BBR failure strength at -12 °C'
set xlabel 'Mixture'
set ylabel 'BBR failure strength at -12 °C, MPa'
set grid lc rgb "#dddddd"
set key top right box opaque width 2
set xrange [0.3:8.7]
set yrange [0:15.05651902106902]
set xtics ('B34' 1, 'A44' 2, 'B44' 3, 'C44' 4, 'D44' 5, 'D43' 6, 'RG3' 7, 'MnSP5' 8)
set label 'c' at 1,9.278299615214397 center offset 0,0.8 front
set label 'bc' at 2,10.655146873778396 center offset 0,0.8 front
set label 'ab' at 3,11.8192304130065 center offset 0,0.8 front
set label 'd' at 4,6.571822350035394 center offset 0,0.8 front
set label 'a' at 5,13.092625235712193 center offset 0,0.8 front
set label 'ab' at 6,12.12064035265557 center offset 0,0.8 front
set label 'c' at 7,9.381928723094374 center offset 0,0.8 front
set label 'c' at 8,8.9635252451622 center offset 0,0.8 front
plot 'anova_bbr_strength_failure_strength__12_letters.dat' index 0 using 1:2:3:4 with yerrorbars pt 7 lc rgb '#1f4e79' title 'mean +/- SD', \
     'anova_bbr_strength_failure_strength__12_letters.dat' index 1 using 1:2 with points ps 0 notitle
