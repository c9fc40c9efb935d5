<?xml version="1.0" encoding="UTF-8"?>
<!-- The message-attack catalogue's reference (docs/platoon.md): no attack, so every alarm is a
     false alarm of the noise. -->
<attacks/>
