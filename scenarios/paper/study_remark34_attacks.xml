<?xml version="1.0" encoding="UTF-8"?>
<!-- Remark 3.4 functionally (issue 21, docs/synthesis.md): piecewise-linear g1(s) and g2(dv), each
     with 8 segments (9 knots), on vehicle 2 over [50, 80) s as the paper's linear attacks. The
     study parameters are the segments' slopes a1..a8 (g1, knots at s = 0 57.42 70 90 120 160 220
     300 440 m, g1(0) = 0, the end segments continued beyond) and b1..b8 (g2, knots at dv = 0 1 2
     4 6 9 12 16 22 m/s, g2(0) = 0). The knots cover what the linear corner's run visits (s from
     the equilibrium 57.42 m to 434 m, dv in [0, 21] m/s); a1 sets g1's offset there. The attack is in C (eq. 3.19) exactly when every slope lies in
     [-1, 0]; all slopes -1 is the linear corner r1 = r2 = -1 (ASV 7.295). -->
<attacks>
    <attack id="remark34" type="additive"
            spacingTable="0:0 57.42:57.42*a1 70:57.42*a1+12.58*a2 90:57.42*a1+12.58*a2+20*a3 120:57.42*a1+12.58*a2+20*a3+30*a4 160:57.42*a1+12.58*a2+20*a3+30*a4+40*a5 220:57.42*a1+12.58*a2+20*a3+30*a4+40*a5+60*a6 300:57.42*a1+12.58*a2+20*a3+30*a4+40*a5+60*a6+80*a7 440:57.42*a1+12.58*a2+20*a3+30*a4+40*a5+60*a6+80*a7+140*a8"
            relativeSpeedTable="0:0 1:1*b1 2:1*b1+1*b2 4:1*b1+1*b2+2*b3 6:1*b1+1*b2+2*b3+2*b4 9:1*b1+1*b2+2*b3+2*b4+3*b5 12:1*b1+1*b2+2*b3+2*b4+3*b5+3*b6 16:1*b1+1*b2+2*b3+2*b4+3*b5+3*b6+4*b7 22:1*b1+1*b2+2*b3+2*b4+3*b5+3*b6+4*b7+6*b8"
            vehicles="v2" begin="50" end="80"/>
</attacks>
