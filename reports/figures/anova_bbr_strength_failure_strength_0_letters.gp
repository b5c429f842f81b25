# gnuplot script written by mixtool; data in anova_bbr_strength_failure_strength_0_letters.dat
# Render another format with: gnuplot -e "outfile='name.png'" this.gp
if (!exists("outfile")) outfile = 'anova_bbr_strength_failure_strength_0_letters.svg'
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
set title 'BBR failure strength at 0 °C'
set xlabel 'Mixture'
set ylabel 'BBR failure strength at 0 °C, MPa'
set grid lc rgb "#dddddd"
set key top right box opaque width 2
set xrange [0.3:8.7]
set yrange [0:12.043778267786266]
set xtics ('B34' 1, 'A44' 2, 'B44' 3, 'C44' 4, 'D44' 5, 'D43' 6, 'RG3' 7, 'MnSP5' 8)
set label 'ab' at 1,9.410191207061642 center offset 0,0.8 front
set label 'a' at 2,10.247450479972438 center offset 0,0.8 front
set label 'a' at 3,10.06694940301962 center offset 0,0.8 front
set label 'b' at 4,8.0890349773415 center offset 0,0.8 front
set label 'a' at 5,10.472850667640232 center offset 0,0.8 front
set label 'a' at 6,9.86757839208774 center offset 0,0.8 front
set label 'ab' at 7,8.909629345503692 center offset 0,0.8 front
set label 'b' at 8,7.870412410386323 center offset 0,0.8 front
plot 'anova_bbr_strength_failure_strength_0_letters.dat' index 0 using 1:2:3:4 with yerrorbars pt 7 lc rgb '#1f4e79' title 'mean +/- SD', \
     'anova_bbr_strength_failure_strength_0_letters.dat' index 1 using 1:2 with points ps 0 notitle
