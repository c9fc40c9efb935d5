<attacks>
<attack id="café" type="additive" spacing="-0.9*s" vehicles="v2" begin="50" end="80"/>
</attacks>
