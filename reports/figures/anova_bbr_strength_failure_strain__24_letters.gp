# gnuplot script written by mixtool; data in anova_bbr_strength_failure_strain__24_letters.dat
# Render another format with: gnuplot -e "outfile='name.png'" this.gp
if (!exists("outfile")) outfile = 'anova_bbr_strength_failure_strain__24_letters.svg'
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
set title 'BBR failure strain at -24 °C'
set xlabel 'Mixture'
set ylabel 'BBR failure strain at -24 °C, %'
set grid lc rgb "#dddddd"
set key top right box opaque width 2
set xrange [0.3:8.7]
set yrange [0:0.5327020890100889]
set xtics ('B34' 1, 'A44' 2, 'B44' 3, 'C44' 4, 'D44' 5, 'D43' 6, 'RG3' 7, 'MnSP5' 8)
set label 'a' at 1,0.1657267069006199 center offset 0,0.8 front
set label 'a' at 2,0.06920173896608679 center offset 0,0.8 front
set label 'a' at 3,0.4632192078348599 center offset 0,0.8 front
set label 'a' at 4,0.2966172019930715 center offset 0,0.8 front
set label 'a' at 5,0.32112478026673674 center offset 0,0.8 front
set label 'a' at 6,0.32270504903244035 center offset 0,0.8 front
set label 'a' at 7,0.07996855054659403 center offset 0,0.8 front
set label 'a' at 8,0.0678872048280744 center offset 0,0.8 front
plot 'anova_bbr_strength_failure_strain__24_letters.dat' index 0 using 1:2:3:4 with yerrorbars pt 7 lc rgb '#1f4e79' title 'mean +/- SD', \
     'anova_bbr_strength_failure_strain__24_letters.dat' index 1 using 1:2 with points ps 0 notitle
