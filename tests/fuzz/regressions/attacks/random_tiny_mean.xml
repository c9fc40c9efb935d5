<attacks>
  <attack id="r" type="additive" spacing="-0.5*s" vehicles="v2" meanOn="1e-300" meanOff="1e-300"/>
</attacks>
