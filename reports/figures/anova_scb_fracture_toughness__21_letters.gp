# gnuplot script written by mixtool; data in anova_scb_fracture_toughness__21_letters.dat
# Render another format with: gnuplot -e "outfile='name.png'" this.gp
if (!exists("outfile")) outfile = 'anova_scb_fracture_toughness__21_letters.svg'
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
set title 'SCB fracture toughness KIc at -21 °C'
set xlabel 'Mixture'
set ylabel 'SCB fracture toughness KIc at -21 °C, MPa m\^0.5'
set grid lc rgb "#dddddd"
set key top right box opaque width 2
set xrange [0.3:9.7]
set yrange [0:0.9793813008429365]
set xtics ('B34' 1, 'A44' 2, 'B44' 3, 'C44' 4, 'D44' 5, 'D43' 6, 'RG3' 7, 'MnSP5' 8, 'UMDSP5' 9)
set label 'a' at 1,0.7192347438299419 center offset 0,0.8 front
set label 'a' at 2,0.7273913771737606 center offset 0,0.8 front
set label 'a' at 3,0.8516359137764666 center offset 0,0.8 front
set label 'a' at 4,0.692333264604738 center offset 0,0.8 front
set label 'a' at 5,0.7786161220451522 center offset 0,0.8 front
set label 'a' at 6,0.8344644881806086 center offset 0,0.8 front
set label 'a' at 7,0.6548256622929322 center offset 0,0.8 front
set label 'a' at 8,0.6354442840777219 center offset 0,0.8 front
set label 'a' at 9,0.8056525744556831 center offset 0,0.8 front
plot 'anova_scb_fracture_toughness__21_letters.dat' index 0 using 1:2:3:4 with yerrorbars pt 7 lc rgb '#1f4e79' title 'mean +/- SD', \
     'anova_scb_fracture_toughness__21_letters.dat' index 1 using 1:2 with points ps 0 notitle
