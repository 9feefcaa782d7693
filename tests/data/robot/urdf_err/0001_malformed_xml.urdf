<?xml version="1.0"?>
<!-- expect: malformed; chain: base -> b -->
<robot name="case">
  <link name="base">
</robot>
