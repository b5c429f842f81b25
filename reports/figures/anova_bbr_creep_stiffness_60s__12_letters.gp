# gnuplot script written by mixtool; data in anova_bbr_creep_stiffness_60s__12_letters.dat
# Render another format with: gnuplot -e "outfile='name.png'" this.gp
if (!exists("outfile")) outfile = 'anova_bbr_creep_stiffness_60s__12_letters.svg'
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
set title 'BBR creep stiffness S(60 s) at -12 °C'
set xlabel 'Mixture'
set ylabel 'BBR creep stiffness S(60 s) at -12 °C, GPa'
set grid lc rgb "#dddddd"
set key top right box opaque width 2
set xrange [0.3:8.7]
set yrange [0:7.196543539636038]
set xtics ('B34' 1, 'A44' 2, 'B44' 3, 'C44' 4, 'D44' 5, 'D43' 6, 'RG3' 7, 'MnSP5' 8)
set label 'ab' at 1,6.257863947509599 center offset 0,0.8 front
set label 'ab' at 2,6.014746884130362 center offset 0,0.8 front
set label 'a' at 3,5.479239927364057 center offset 0,0.8 front
set label 'ab' at 4,4.544577612164568 center offset 0,0.8 front
set label 'b' at 5,3.811218467515641 center offset 0,0.8 front
set label 'ab' at 6,4.276893904168687 center offset 0,0.8 front
set label 'ab' at 7,4.645058868323216 center offset 0,0.8 front
set label 'ab' at 8,4.124092392474349 center offset 0,0.8 front
plot 'anova_bbr_creep_stiffness_60s__12_letters.dat' index 0 using 1:2:3:4 with yerrorbars pt 7 lc rgb '#1f4e79' title 'mean +/- SD', \
     'anova_bbr_creep_stiffness_60s__12_letters.dat' index 1 using 1:2 with points ps 0 notitle
