<attacks>
<attack id="ab&#0;cd" type="additive" spacing="-0.9*s" vehicles="v2" begin="50" end="80"/>
</attacks>
<attacks/>
trailing
