# gnuplot script written by mixtool; data in anova_bbr_strength_failure_strength__24_letters.dat
# Render another format with: gnuplot -e "outfile='name.png'" this.gp
if (!exists("outfile")) outfile = 'anova_bbr_strength_failure_strength__24_letters.svg'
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
set title 'BBR failure strength at -24 °C'
set xlabel 'Mixture'
set ylabel 'BBR failure strength at -24 °C, MPa'
set grid lc rgb "#dddddd"
set key top right box opaque width 2
set xrange [0.3:8.7]
set yrange [0:13.916597116127114]
set xtics ('B34' 1, 'A44' 2, 'B44' 3, 'C44' 4, 'D44' 5, 'D43' 6, 'RG3' 7, 'MnSP5' 8)
set label 'bc' at 1,9.13648188982189 center offset 0,0.8 front
set label 'bc' at 2,9.283366940744333 center offset 0,0.8 front
set label 'bc' at 3,9.821831203281638 center offset 0,0.8 front
set label 'd' at 4,7.0988657053757045 center offset 0,0.8 front
set label 'a' at 5,12.101388796632275 center offset 0,0.8 front
set label 'ab' at 6,10.766182591439113 center offset 0,0.8 front
set label 'cd' at 7,8.231209614269396 center offset 0,0.8 front
set label 'd' at 8,6.8346726216361 center offset 0,0.8 front
plot 'anova_bbr_strength_failure_strength__24_letters.dat' index 0 using 1:2:3:4 with yerrorbars pt 7 lc rgb '#1f4e79' title 'mean +/- SD', \
     'anova_bbr_strength_failure_strength__24_letters.dat' index 1 using 1:2 with points ps 0 notitle
