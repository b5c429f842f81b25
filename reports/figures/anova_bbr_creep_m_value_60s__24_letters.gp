# gnuplot script written by mixtool; data in anova_bbr_creep_m_value_60s__24_letters.dat
# Render another format with: gnuplot -e "outfile='name.png'" this.gp
if (!exists("outfile")) outfile = 'anova_bbr_creep_m_value_60s__24_letters.svg'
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
set title 'BBR m-value at 60 s at -24 °C'
set xlabel 'Mixture'
set ylabel 'BBR m-value at 60 s at -24 °C'
set grid lc rgb "#dddddd"
set key top right box opaque width 2
set xrange [0.3:8.7]
set yrange [0:0.15792232117544616]
set xtics ('B34' 1, 'A44' 2, 'B44' 3, 'C44' 4, 'D44' 5, 'D43' 6, 'RG3' 7, 'MnSP5' 8)
set label 'b' at 1,0.09598091889778845 center offset 0,0.8 front
set label 'b' at 2,0.08940195831704527 center offset 0,0.8 front
set label 'a' at 3,0.13732375754386625 center offset 0,0.8 front
set label 'b' at 4,0.0986039087133 center offset 0,0.8 front
set label 'b' at 5,0.10597137834668269 center offset 0,0.8 front
set label 'b' at 6,0.0928464262537306 center offset 0,0.8 front
set label 'b' at 7,0.09572907223642006 center offset 0,0.8 front
set label 'ab' at 8,0.11061009288889724 center offset 0,0.8 front
plot 'anova_bbr_creep_m_value_60s__24_letters.dat' index 0 using 1:2:3:4 with yerrorbars pt 7 lc rgb '#1f4e79' title 'mean +/- SD', \
     'anova_bbr_creep_m_value_60s__24_letters.dat' index 1 using 1:2 with points ps 0 notitle
