# gnuplot script written by mixtool; data in anova_bbr_strength_failure_strain__12_letters.dat
# Render another format with: gnuplot -e "outfile='name.png'" this.gp
if (!exists("outfile")) outfile = 'anova_bbr_strength_failure_strain__12_letters.svg'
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
set title 'BBR failure strain at -12 °C'
set xlabel 'Mixture'
set ylabel 'BBR failure strain at -12 °C, %'
set grid lc rgb "#dddddd"
set key top right box opaque width 2
set xrange [0.3:8.7]
set yrange [0:0.49068333175833173]
set xtics ('B34' 1, 'A44' 2, 'B44' 3, 'C44' 4, 'D44' 5, 'D43' 6, 'RG3' 7, 'MnSP5' 8)
set label 'ab' at 1,0.41761829874786394 center offset 0,0.8 front
set label 'b' at 2,0.2184186740834567 center offset 0,0.8 front
set label 'b' at 3,0.2108134571851963 center offset 0,0.8 front
set label 'b' at 4,0.1706724632202893 center offset 0,0.8 front
set label 'a' at 5,0.42668115805072326 center offset 0,0.8 front
set label 'ab' at 6,0.2856019662378358 center offset 0,0.8 front
set label 'b' at 7,0.23995229724447115 center offset 0,0.8 front
set label 'b' at 8,0.2233015314963141 center offset 0,0.8 front
plot 'anova_bbr_strength_failure_strain__12_letters.dat' index 0 using 1:2:3:4 with yerrorbars pt 7 lc rgb '#1f4e79' title 'mean +/- SD', \
     'anova_bbr_strength_failure_strain__12_letters.dat' index 1 using 1:2 with points ps 0 notitle
