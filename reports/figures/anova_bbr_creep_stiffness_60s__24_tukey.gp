# gnuplot script written by mixtool; data in anova_bbr_creep_stiffness_60s__24_tukey.dat
# Render another format with: gnuplot -e "outfile='name.png'" this.gp
if (!exists("outfile")) outfile = 'anova_bbr_creep_stiffness_60s__24_tukey.svg'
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
set title 'Tukey 95% simultaneous intervals: BBR creep stiffness S(60 s) at -24 C'
set xlabel 'Difference of means, GPa'
set ylabel ''
set grid lc rgb "#dddddd"
set key outside bottom center horizontal box opaque
set yrange [0.3:28.7]
set ytics ('B34-A44' 28, 'B34-B44' 27, 'B34-C44' 26, 'B34-D44' 25, 'B34-D43' 24, 'B34-RG3' 23, 'B34-MnSP5' 22, 'A44-B44' 21, 'A44-C44' 20, 'A44-D44' 19, 'A44-D43' 18, 'A44-RG3' 17, 'A44-MnSP5' 16, 'B44-C44' 15, 'B44-D44' 14, 'B44-D43' 13, 'B44-RG3' 12, 'B44-MnSP5' 11, 'C44-D44' 10, 'C44-D43' 9, 'C44-RG3' 8, 'C44-MnSP5' 7, 'D44-D43' 6, 'D44-RG3' 5, 'D44-MnSP5' 4, 'D43-RG3' 3, 'D43-MnSP5' 2, 'RG3-MnSP5' 1)
set arrow from 0, graph 0 to 0, graph 1 nohead dt 2 lc rgb '#333333'
set ytics font ',8'
plot 'anova_bbr_creep_stiffness_60s__24_tukey.dat' index 0 using 1:2:3:4 with xerrorbars pt 7 lc rgb '#c0392b' title 'significant', \
     'anova_bbr_creep_stiffness_60s__24_tukey.dat' index 1 using 1:2:3:4 with xerrorbars pt 7 lc rgb '#7f8c8d' title 'not significant'
