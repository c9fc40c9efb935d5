<attacks>
  <attack id="a" type="additive" spacing="-0.5*s" vehicles="v2 v2" begin="0" end="10"/>
</attacks>
