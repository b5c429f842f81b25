# gnuplot script written by mixtool; data in anova_bbr_creep_stiffness_60s__12_tukey.dat
# Render another format with: gnuplot -e "outfile='name.png'" this.gp
if (!exists("outfile")) outfile = 'anova_bbr_creep_stiffness_60s__12_tukey.svg'
ext = outfile[strlen(outfile)-2:strlen(outfile)]
if (ext eq "png") {
  set terminal pngcairo size 800,624 enhanced font "Sans,11"
} else { if (ext eq "pdf") {
  set terminal pdfcairo size 8in,6.24in enhanced font "Sans,9"
} else {
  set terminal svg size 800,624 enhanced font "Sans,12" background "white"
} }
set output outfile
set encoding utf8
set title 'Tukey 95% simultaneous intervals: BBR creep stiffness S(60 s) at -12 °C'
set xlabel 'Difference of means, GPa'
set ylabel ''
set grid lc rgb "#dddddd"
set key outside top center horizontal box opaque width 2
set yrange [0.3:28.7]
set ytics ('A44-B34' 28, 'B44-B34' 27, 'C44-B34' 26, 'D44-B34' 25, 'D43-B34' 24, 'RG3-B34' 23, 'MnSP5-B34' 22, 'B44-A44' 21, 'C44-A44' 20, 'D44-A44' 19, 'D43-A44' 18, 'RG3-A44' 17, 'MnSP5-A44' 16, 'C44-B44' 15, 'D44-B44' 14, 'D43-B44' 13, 'RG3-B44' 12, 'MnSP5-B44' 11, 'D44-C44' 10, 'D43-C44' 9, 'RG3-C44' 8, 'MnSP5-C44' 7, 'D43-D44' 6, 'RG3-D44' 5, 'MnSP5-D44' 4, 'RG3-D43' 3, 'MnSP5-D43' 2, 'MnSP5-RG3' 1)
set arrow from 0, graph 0 to 0, graph 1 nohead dt 2 lc rgb '#333333'
set ytics font ',8'
plot 'anova_bbr_creep_stiffness_60s__12_tukey.dat' index 0 using 1:2:3:4 with xerrorbars pt 7 lc rgb '#c0392b' title 'significant', \
     'anova_bbr_creep_stiffness_60s__12_tukey.dat' index 1 using 1:2:3:4 with xerrorbars pt 7 lc rgb '#7f8c8d' title 'not significant'
