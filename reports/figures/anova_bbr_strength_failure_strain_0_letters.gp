# gnuplot script written by mixtool; data in anova_bbr_strength_failure_strain_0_letters.dat
# Render another format with: gnuplot -e "outfile='name.png'" this.gp
if (!exists("outfile")) outfile = 'anova_bbr_strength_failure_strain_0_letters.svg'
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
set title 'BBR failure strain at 0 °C'
set xlabel 'Mixture'
set ylabel 'BBR failure strain at 0 °C, %'
set grid lc rgb "#dddddd"
set key top right box opaque width 2
set xrange [0.3:8.7]
set yrange [0:1.8423675619380617]
set xtics ('B34' 1, 'A44' 2, 'B44' 3, 'C44' 4, 'D44' 5, 'D43' 6, 'RG3' 7, 'MnSP5' 8)
set label 'b' at 1,0.983720284787676 center offset 0,0.8 front
set label 'b' at 2,0.8303579686862295 center offset 0,0.8 front
set label 'ab' at 3,1.602058749511358 center offset 0,0.8 front
set label 'ab' at 4,1.0939393738106782 center offset 0,0.8 front
set label 'a' at 5,1.5323905544983805 center offset 0,0.8 front
set label 'b' at 6,0.8266030629926282 center offset 0,0.8 front
set label 'b' at 7,1.0014361033482773 center offset 0,0.8 front
set label 'b' at 8,0.9764599547260416 center offset 0,0.8 front
plot 'anova_bbr_strength_failure_strain_0_letters.dat' index 0 using 1:2:3:4 with yerrorbars pt 7 lc rgb '#1f4e79' title 'mean +/- SD', \
     'anova_bbr_strength_failure_strain_0_letters.dat' index 1 using 1:2 with points ps 0 notitle
