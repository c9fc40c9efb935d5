<attacks>
  <attack id="r" type="additive" spacing="-0.5*s" vehicles="v2" meanOn="1e-6" meanOff="1e-6"/>
</attacks>
