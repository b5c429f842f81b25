# gnuplot script written by mixtool; data in anova_idt_creep_stiffness_60s__12_letters.dat
# Render another format with: gnuplot -e "outfile='name.png'" this.gp
if (!exists("outfile")) outfile = 'anova_idt_creep_stiffness_60s__12_letters.svg'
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
set title 'IDT creep stiffness S(60 s) at -12 °C'
set xlabel 'Mixture'
set ylabel 'IDT creep stiffness S(60 s) at -12 °C, GPa'
set grid lc rgb "#dddddd"
set key top right box opaque width 2
set xrange [0.3:9.7]
set yrange [0:17.4789651721934]
set xtics ('B34' 1, 'A44' 2, 'B44' 3, 'C44' 4, 'D44' 5, 'D43' 6, 'RG3' 7, 'MnSP5' 8, 'UMDSP5' 9)
set label 'a' at 1,15.199100149733393 center offset 0,0.8 front
set label 'b' at 2,8.22854899259167 center offset 0,0.8 front
set label 'b' at 3,8.591899741477468 center offset 0,0.8 front
set label 'b' at 4,8.75923550888597 center offset 0,0.8 front
set label 'b' at 5,7.076375226152507 center offset 0,0.8 front
set label 'b' at 6,8.505448172085927 center offset 0,0.8 front
set label 'b' at 7,9.903925494994882 center offset 0,0.8 front
set label 'b' at 8,6.7572298164935924 center offset 0,0.8 front
set label 'b' at 9,8.948402511531516 center offset 0,0.8 front
plot 'anova_idt_creep_stiffness_60s__12_letters.dat' index 0 using 1:2:3:4 with yerrorbars pt 7 lc rgb '#1f4e79' title 'mean +/- SD', \
     'anova_idt_creep_stiffness_60s__12_letters.dat' index 1 using 1:2 with points ps 0 notitle
