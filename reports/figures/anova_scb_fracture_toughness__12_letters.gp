# gnuplot script written by mixtool; data in anova_scb_fracture_toughness__12_letters.dat
# Render another format with: gnuplot -e "outfile='name.png'" this.gp
if (!exists("outfile")) outfile = 'anova_scb_fracture_toughness__12_letters.svg'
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
set title 'SCB fracture toughness KIc at -12 °C'
set xlabel 'Mixture'
set ylabel 'SCB fracture toughness KIc at -12 °C, MPa m\^0.5'
set grid lc rgb "#dddddd"
set key top right box opaque width 2
set xrange [0.3:3.7]
set yrange [0:0.7915918783971981]
set xtics ('RG3' 1, 'MnSP5' 2, 'UMDSP5' 3)
set label 'a' at 1,0.6174709437154887 center offset 0,0.8 front
set label 'a' at 2,0.5551135192126215 center offset 0,0.8 front
set label 'a' at 3,0.6883407638236506 center offset 0,0.8 front
plot 'anova_scb_fracture_toughness__12_letters.dat' index 0 using 1:2:3:4 with yerrorbars pt 7 lc rgb '#1f4e79' title 'mean +/- SD', \
     'anova_scb_fracture_toughness__12_letters.dat' index 1 using 1:2 with points ps 0 notitle
