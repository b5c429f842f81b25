# gnuplot script written by mixtool; data in anova_scb_fracture_energy__21_letters.dat
# Render another format with: gnuplot -e "outfile='name.png'" this.gp
if (!exists("outfile")) outfile = 'anova_scb_fracture_energy__21_letters.svg'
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
set title 'SCB fracture energy Gf at -21 °C'
set xlabel 'Mixture'
set ylabel 'SCB fracture energy Gf at -21 °C, kJ/m2'
set grid lc rgb "#dddddd"
set key top right box opaque width 2
set xrange [0.3:9.7]
set yrange [0:0.7078596149638254]
set xtics ('B34' 1, 'A44' 2, 'B44' 3, 'C44' 4, 'D44' 5, 'D43' 6, 'RG3' 7, 'MnSP5' 8, 'UMDSP5' 9)
set label 'a' at 1,0.43495438612916526 center offset 0,0.8 front
set label 'a' at 2,0.43344178433808433 center offset 0,0.8 front
set label 'a' at 3,0.48553009996854396 center offset 0,0.8 front
set label 'a' at 4,0.6155300999685439 center offset 0,0.8 front
set label 'a' at 5,0.4457992088409515 center offset 0,0.8 front
set label 'a' at 6,0.545474693324945 center offset 0,0.8 front
set label 'a' at 7,0.3776363261480389 center offset 0,0.8 front
set label 'a' at 8,0.5046665292094759 center offset 0,0.8 front
set label 'a' at 9,0.48849989690710693 center offset 0,0.8 front
plot 'anova_scb_fracture_energy__21_letters.dat' index 0 using 1:2:3:4 with yerrorbars pt 7 lc rgb '#1f4e79' title 'mean +/- SD', \
     'anova_scb_fracture_energy__21_letters.dat' index 1 using 1:2 with points ps 0 notitle
