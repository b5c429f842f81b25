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
set title 'Pearson correlation at -24 °C'
set xlabel ''
set ylabel ''
set grid lc rgb "#dddddd"
set key top left box opaque width 2
set xrange [-0.5:12.5]
set yrange [-0.5:12.5]
set xtics ('BBR S(60 s), GPa' 0, 'BBR m-value (60 s)' 1, 'BBR failure strength, MPa' 2, 'BBR failure strain, %%' 3, 'SCB fracture energy Gf, kJ/m²' 4, 'SCB fracture toughness KIc, MPa·√m' 5, 'Binder content, %%' 6, 'Gmm' 7, 'Gmb' 8, 'Air voids, %%' 9, 'VMA, %%' 10, 'NMAS, mm' 11, 'Ndesign' 12)
set ytics ('BBR S(60 s), GPa' 12, 'BBR m-value (60 s)' 11, 'BBR failure strength, MPa' 10, 'BBR failure strain, %%' 9, 'SCB fracture energy Gf, kJ/m²' 8, 'SCB fracture toughness KIc, MPa·√m' 7, 'Binder content, %%' 6, 'Gmm' 5, 'Gmb' 4, 'Air voids, %%' 3, 'VMA, %%' 2, 'NMAS, mm' 1, 'Ndesign' 0)
set palette defined (-1 '#4393c3', 0 '#f7f7f7', 1 '#d6604d')
set cbrange [-1:1]
set xtics rotate by 45 right font ',9'
set ytics font ',9'
unset grid
unset key
set cblabel 'r'
set label '1.00' at 0,12 center font ',8' front tc rgb '#111111'
set label '0.78' at 0,11 center font ',8' front tc rgb '#111111'
set label '1.00' at 1,11 center font ',8' front tc rgb '#111111'
set label '-0.21' at 0,10 center font ',8' front tc rgb '#111111'
set label '-0.20' at 1,10 center font ',8' front tc rgb '#111111'
set label '1.00' at 2,10 center font ',8' front tc rgb '#111111'
set label '-0.11' at 0,9 center font ',8' front tc rgb '#111111'
set label '0.17' at 1,9 center font ',8' front tc rgb '#111111'
set label '0.73' at 2,9 center font ',8' front tc rgb '#111111'
set label '1.00' at 3,9 center font ',8' front tc rgb '#111111'
set label '-0.28' at 0,8 center font ',8' front tc rgb '#111111'
set label '-0.03' at 1,8 center font ',8' front tc rgb '#111111'
set label '-0.01' at 2,8 center font ',8' front tc rgb '#111111'
set label '0.48' at 3,8 center font ',8' front tc rgb '#111111'
set label '1.00' at 4,8 center font ',8' front tc rgb '#111111'
set label '-0.33' at 0,7 center font ',8' front tc rgb '#111111'
set label '-0.48' at 1,7 center font ',8' front tc rgb '#111111'
set label '0.84' at 2,7 center font ',8' front tc rgb '#111111'
set label '0.65' at 3,7 center font ',8' front tc rgb '#111111'
set label '0.28' at 4,7 center font ',8' front tc rgb '#111111'
set label '1.00' at 5,7 center font ',8' front tc rgb '#111111'
set label '-0.51' at 0,6 center font ',8' front tc rgb '#111111'
set label '-0.30' at 1,6 center font ',8' front tc rgb '#111111'
set label '0.49' at 2,6 center font ',8' front tc rgb '#111111'
set label '0.44' at 3,6 center font ',8' front tc rgb '#111111'
set label '0.61' at 4,6 center font ',8' front tc rgb '#111111'
set label '0.51' at 5,6 center font ',8' front tc rgb '#111111'
set label '1.00' at 6,6 center font ',8' front tc rgb '#111111'
set label '0.63' at 0,5 center font ',8' front tc rgb '#111111'
set label '0.31' at 1,5 center font ',8' front tc rgb '#111111'
set label '-0.67' at 2,5 center font ',8' front tc rgb '#111111'
set label '-0.54' at 3,5 center font ',8' front tc rgb '#111111'
set label '-0.40' at 4,5 center font ',8' front tc rgb '#111111'
set label '-0.55' at 5,5 center font ',8' front tc rgb '#111111'
set label '-0.88' at 6,5 center font ',8' front tc rgb '#111111'
set label '1.00' at 7,5 center font ',8' front tc rgb '#111111'
set label '0.66' at 0,4 center font ',8' front tc rgb '#111111'
set label '0.31' at 1,4 center font ',8' front tc rgb '#111111'
set label '-0.17' at 2,4 center font ',8' front tc rgb '#111111'
set label '-0.30' at 3,4 center font ',8' front tc rgb '#111111'
set label '-0.69' at 4,4 center font ',8' front tc rgb '#111111'
set label '-0.25' at 5,4 center font ',8' front tc rgb '#111111'
set label '-0.76' at 6,4 center font ',8' front tc rgb '#111111'
set label '0.83' at 7,4 center font ',8' front tc rgb '#111111'
set label '1.00' at 8,4 center font ',8' front tc rgb '#111111'
set label '0.07' at 0,3 center font ',8' front tc rgb '#111111'
set label '0.08' at 1,3 center font ',8' front tc rgb '#111111'
set label '-0.86' at 2,3 center font ',8' front tc rgb '#111111'
set label '-0.45' at 3,3 center font ',8' front tc rgb '#111111'
set label '0.36' at 4,3 center font ',8' front tc rgb '#111111'
set label '-0.55' at 5,3 center font ',8' front tc rgb '#111111'
set label '-0.26' at 6,3 center font ',8' front tc rgb '#111111'
set label '0.34' at 7,3 center font ',8' front tc rgb '#111111'
set label '-0.25' at 8,3 center font ',8' front tc rgb '#111111'
set label '1.00' at 9,3 center font ',8' front tc rgb '#111111'
set label '-0.65' at 0,2 center font ',8' front tc rgb '#111111'
set label '-0.33' at 1,2 center font ',8' front tc rgb '#111111'
set label '0.30' at 2,2 center font ',8' front tc rgb '#111111'
set label '0.37' at 3,2 center font ',8' front tc rgb '#111111'
set label '0.69' at 4,2 center font ',8' front tc rgb '#111111'
set label '0.36' at 5,2 center font ',8' front tc rgb '#111111'
set label '0.91' at 6,2 center font ',8' front tc rgb '#111111'
set label '-0.87' at 7,2 center font ',8' front tc rgb '#111111'
set label '-0.90' at 8,2 center font ',8' front tc rgb '#111111'
set label '0.01' at 9,2 center font ',8' front tc rgb '#111111'
set label '1.00' at 10,2 center font ',8' front tc rgb '#111111'
set label '0.37' at 0,1 center font ',8' front tc rgb '#111111'
set label '0.35' at 1,1 center font ',8' front tc rgb '#111111'
set label '-0.85' at 2,1 center font ',8' front tc rgb '#111111'
set label '-0.42' at 3,1 center font ',8' front tc rgb '#111111'
set label '0.00' at 4,1 center font ',8' front tc rgb '#111111'
set label '-0.68' at 5,1 center font ',8' front tc rgb '#111111'
set label '-0.71' at 6,1 center font ',8' front tc rgb '#111111'
set label '0.73' at 7,1 center font ',8' front tc rgb '#111111'
set label '0.27' at 8,1 center font ',8' front tc rgb '#111111'
set label '0.80' at 9,1 center font ',8' front tc rgb '#111111'
set label '-0.52' at 10,1 center font ',8' front tc rgb '#111111'
set label '1.00' at 11,1 center font ',8' front tc rgb '#111111'
set label '0.51' at 0,0 center font ',8' front tc rgb '#111111'
set label '0.23' at 1,0 center font ',8' front tc rgb '#111111'
set label '-0.09' at 2,0 center font ',8' front tc rgb '#111111'
set label '-0.05' at 3,0 center font ',8' front tc rgb '#111111'
set label '-0.31' at 4,0 center font ',8' front tc rgb '#111111'
set label '-0.04' at 5,0 center font ',8' front tc rgb '#111111'
set label '-0.48' at 6,0 center font ',8' front tc rgb '#111111'
set label '0.29' at 7,0 center font ',8' front tc rgb '#111111'
set label '0.10' at 8,0 center font ',8' front tc rgb '#111111'
set label '0.32' at 9,0 center font ',8' front tc rgb '#111111'
set label '-0.40' at 10,0 center font ',8' front tc rgb '#111111'
set label '0.40' at 11,0 center font ',8' front tc rgb '#111111'
set label '1.00' at 12,0 center font ',8' front tc rgb '#111111'
plot 'correlation_-24C_heatmap.dat' index 0 using 1:2:(0.5):(0.5):6 with boxxyerror fs solid 1.0 border lc rgb "#ffffff" fc palette notitle, \
     'correlation_-24C_heatmap.dat' index 1 using 1:2 with points ps 0 notitle
