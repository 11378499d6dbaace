<!-- The controller nodelet in manager $(arg manager): pose + plan -> cmd_vel_stamped + cmd_vel. -->
<launch>
  <arg name="manager"/>
  <arg name="controller" default="pd" doc="pd | open_loop"/>
  <arg name="controller_params" default="" doc="YAML loaded over config/controller.yaml (same keys); empty = none"/>
  <arg name="hold_while_recovering" default="" doc="true | false: ~recovery_hold/enabled (zero commands while localization/status says recovering; needs the localization nodelet's status); empty = config/controller.yaml's (false)"/>
  <node pkg="nodelet" type="nodelet" name="controller" args="load entropy_explorer/Controller $(arg manager) --no-bond"
        required="true" output="screen">
    <rosparam file="$(find entropy_explorer)/config/controller.yaml" command="load"/>
    <rosparam if="$(eval arg('controller_params') != '')" file="$(arg controller_params)" command="load"/>
    <param name="controller" value="$(arg controller)"/>
    <param if="$(eval arg('hold_while_recovering') != '')" name="recovery_hold/enabled" value="$(arg hold_while_recovering)"/>
  </node>
</launch>
