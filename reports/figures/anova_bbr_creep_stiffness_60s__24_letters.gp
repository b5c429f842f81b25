# gnuplot script written by mixtool; data in anova_bbr_creep_stiffness_60s__24_letters.dat
# Render another format with: gnuplot -e "outfile='name.png'" this.gp
if (!exists("outfile")) outfile = 'anova_bbr_creep_stiffness_60s__24_letters.svg'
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
set title 'BBR creep stiffness S(60 s) at -24 °C'
set xlabel 'Mixture'
set ylabel 'BBR creep stiffness S(60 s) at -24 °C, GPa'
set grid lc rgb "#dddddd"
set key top right box opaque width 2
set xrange [0.3:8.7]
set yrange [0:17.319604806193805]
set xtics ('B34' 1, 'A44' 2, 'B44' 3, 'C44' 4, 'D44' 5, 'D43' 6, 'RG3' 7, 'MnSP5' 8)
set label 'bc' at 1,9.307484439767048 center offset 0,0.8 front
set label 'ab' at 2,11.411883530680052 center offset 0,0.8 front
set label 'a' at 3,15.060525918429397 center offset 0,0.8 front
set label 'bc' at 4,9.964295624234754 center offset 0,0.8 front
set label 'c' at 5,9.437785587379716 center offset 0,0.8 front
set label 'bc' at 6,9.245434543501934 center offset 0,0.8 front
set label 'bc' at 7,9.821948543888542 center offset 0,0.8 front
set label 'bc' at 8,9.288146992590253 center offset 0,0.8 front
plot 'anova_bbr_creep_stiffness_60s__24_letters.dat' index 0 using 1:2:3:4 with yerrorbars pt 7 lc rgb '#1f4e79' title 'mean +/- SD', \
     'anova_bbr_creep_stiffness_60s__24_letters.dat' index 1 using 1:2 with points ps 0 notitle
