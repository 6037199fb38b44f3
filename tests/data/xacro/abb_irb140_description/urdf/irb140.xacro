<?xml version="1.0" ?>

<robot name="abb_irb140" xmlns:xacro="http://ros.org/wiki/xacro">
	<xacro:include filename="$(find abb_irb140)/urdf/irb140_macro.xacro"/>
	<xacro:abb_irb140 prefix=""/>
</robot>
