# gnuplot script written by mixtool; data in anova_idt_creep_stiffness_500s__12_tukey.dat
# Render another format with: gnuplot -e "outfile='name.png'" this.gp
if (!exists("outfile")) outfile = 'anova_idt_creep_stiffness_500s__12_tukey.svg'
ext = outfile[strlen(outfile)-2:strlen(outfile)]
if (ext eq "png") {
  set terminal pngcairo size 800,768 enhanced font "Sans,11"
} else { if (ext eq "pdf") {
  set terminal pdfcairo size 8in,7.68in enhanced font "Sans,9"
} else {
  set terminal svg size 800,768 enhanced font "Sans,12" background "white"
} }
set output outfile
set encoding utf8
set title 'Tukey 95% simultaneous intervals: IDT creep stiffness S(500 s) at -12 C'
set xlabel 'Difference of means, GPa'
set ylabel ''
set grid lc rgb "#dddddd"
set key outside bottom center horizontal box opaque
set yrange [0.3:36.7]
set ytics ('B34-A44' 36, 'B34-B44' 35, 'B34-C44' 34, 'B34-D44' 33, 'B34-D43' 32, 'B34-RG3' 31, 'B34-MnSP5' 30, 'B34-UMDSP5' 29, 'A44-B44' 28, 'A44-C44' 27, 'A44-D44' 26, 'A44-D43' 25, 'A44-RG3' 24, 'A44-MnSP5' 23, 'A44-UMDSP5' 22, 'B44-C44' 21, 'B44-D44' 20, 'B44-D43' 19, 'B44-RG3' 18, 'B44-MnSP5' 17, 'B44-UMDSP5' 16, 'C44-D44' 15, 'C44-D43' 14, 'C44-RG3' 13, 'C44-MnSP5' 12, 'C44-UMDSP5' 11, 'D44-D43' 10, 'D44-RG3' 9, 'D44-MnSP5' 8, 'D44-UMDSP5' 7, 'D43-RG3' 6, 'D43-MnSP5' 5, 'D43-UMDSP5' 4, 'RG3-MnSP5' 3, 'RG3-UMDSP5' 2, 'MnSP5-UMDSP5' 1)
set arrow from 0, graph 0 to 0, graph 1 nohead dt 2 lc rgb '#333333'
set ytics font ',8'
plot 'anova_idt_creep_stiffness_500s__12_tukey.dat' index 0 using 1:2:3:4 with xerrorbars pt 7 lc rgb '#c0392b' title 'significant', \
     'anova_idt_creep_stiffness_500s__12_tukey.dat' index 1 using 1:2:3:4 with xerrorbars pt 7 lc rgb '#7f8c8d' title 'not significant'
