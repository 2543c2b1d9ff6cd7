<!-- The operator's status page (status_page node, docs/operator.md): plain HTTP on bind_address,
     for a phone or laptop on the rover's own network.  Used by rover.launch (status_page:=true,
     default) and sim.launch (status_page:=true).  It may die and respawn (e.g. started before the
     Wi-Fi address exists): the rover does not depend on it. -->
<launch>
  <arg name="bind" default="" doc="IPv4 address to listen on; empty = config/status_page.yaml's (127.0.0.1)"/>
  <arg name="port" default="" doc="TCP port; empty = config/status_page.yaml's (8080)"/>
  <arg name="token_file" default="" doc="file with the command token; empty = config/status_page.yaml's, none = read-only"/>

  <node pkg="cotton_rover" type="status_page" name="status_page" respawn="true" respawn_delay="5">
    <rosparam command="load" file="$(find cotton_rover)/config/status_page.yaml"/>
    <param if="$(eval bind != '')" name="bind_address" type="str" value="$(arg bind)"/>
    <param if="$(eval port != '')" name="port" type="int" value="$(arg port)"/>
    <param if="$(eval token_file != '')" name="token_file" type="str" value="$(arg token_file)"/>
  </node>
</launch>
