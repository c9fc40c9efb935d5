<?xml version="1.0" encoding="UTF-8"?>
<!-- Induction loops (E1), one per lane, at four cross-sections (lane 0 = rightmost):
       det_up_*    km 1.0, upstream of the on-ramp        (main_in,  pos 1000)
       det_ramp_0  on the ramp, 100 m before it joins      (ramp,     pos 504)
       det_down_*  km 3.3, 500 m downstream of the merge   (main_out, pos 496)
       det_end_*   km 8.5, near the end of the freeway     (main_out, pos 5696): throughput
     A vehicle starting at 0 s reaches km 8.5 after about 330 s, so short runs (freeway_small)
     see counts at det_up_* and det_down_* only.
     acc-attack reads the counts through the induction-loop API; the loops' own output is
     discarded (file="NUL"), so runs never write into this folder. -->
<additional>
    <inductionLoop id="det_up_0"   lane="main_in_0"  pos="1000" period="60" file="NUL"/>
    <inductionLoop id="det_up_1"   lane="main_in_1"  pos="1000" period="60" file="NUL"/>
    <inductionLoop id="det_up_2"   lane="main_in_2"  pos="1000" period="60" file="NUL"/>
    <inductionLoop id="det_ramp_0" lane="ramp_0"     pos="504"  period="60" file="NUL"/>
    <inductionLoop id="det_down_0" lane="main_out_0" pos="496"  period="60" file="NUL"/>
    <inductionLoop id="det_down_1" lane="main_out_1" pos="496"  period="60" file="NUL"/>
    <inductionLoop id="det_down_2" lane="main_out_2" pos="496"  period="60" file="NUL"/>
    <inductionLoop id="det_end_0"  lane="main_out_0" pos="5696" period="60" file="NUL"/>
    <inductionLoop id="det_end_1"  lane="main_out_1" pos="5696" period="60" file="NUL"/>
    <inductionLoop id="det_end_2"  lane="main_out_2" pos="5696" period="60" file="NUL"/>
</additional>
