<?xml version="1.0"?>
<package format="2">
  <name>toy_description</name>
  <version>0.0.1</version>
  <description>Test package for package:// resolution.</description>
</package>
