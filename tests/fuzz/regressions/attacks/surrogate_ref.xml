<attacks>
<attack id="a&#xD800;" type="additive" spacing="-0.9*sÿ" vehicles="v2" begin="50" end="80"/>
</attacks>
