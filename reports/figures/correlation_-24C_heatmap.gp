# gnuplot script written by mixtool; data in correlation_-24C_heatmap.dat
# Render another format with: gnuplot -e "outfile='name.png'" this.gp
if (!exists("outfile")) outfile = 'correlation_-24C_heatmap.svg'
ext = outfile[strlen(outfile)-2:strlen(outfile)]
if (ext eq "png") {
  set terminal pngcairo size 860,820 enhanced font "Sans,11"
} else { if (ext eq "pdf") {
  set terminal pdfcairo size 8.6in,8.2in enhanced font "Sans,9"
} else {
  set terminal svg size 860,820 enhanced font "Sans,12" background "white"
} }
set output outfile
set encoding utf8
set title 'Pearson correlation at -24 C'
set xlabel ''
set ylabel ''
set grid lc rgb "#dddddd"
set key top left box opaque
set xrange [-0.5:12.5]
set yrange [-0.5:12.5]
set xtics ('bbr\_stiffness\_60s' 0, 'bbr\_m\_value\_60s' 1, 'bbr\_failure\_strength' 2, 'bbr\_failure\_strain' 3, 'scb\_fracture\_energy' 4, 'scb\_fracture\_toughness' 5, 'binder\_content\_pct' 6, 'gmm' 7, 'gmb' 8, 'air\_voids\_pct' 9, 'vma\_pct' 10, 'nmas\_mm' 11, 'ndesign' 12)
set ytics ('bbr\_stiffness\_60s' 12, 'bbr\_m\_value\_60s' 11, 'bbr\_failure\_strength' 10, 'bbr\_failure\_strain' 9, 'scb\_fracture\_energy' 8, 'scb\_fracture\_toughness' 7, 'binder\_content\_pct' 6, 'gmm' 5, 'gmb' 4, 'air\_voids\_pct' 3, 'vma\_pct' 2, 'nmas\_mm' 1, 'ndesign' 0)
set palette defined (-1 '#2166ac', 0 '#f7f7f7', 1 '#b2182b')
set cbrange [-1:1]
set xtics rotate by 45 right font ',9'
set ytics font ',9'
unset grid
set size square
unset key
set cblabel 'r'
plot 'correlation_-24C_heatmap.dat' index 0 using 1:2:6 with image notitle
