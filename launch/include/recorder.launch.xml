<!-- The recorder nodelet in manager $(arg manager): records the run into an lz4 bag from
     inside the manager, so a lockstep run loses nothing (each message at its own stamp). The
     bag is written as BAG.active and renamed to BAG when the manager shuts down. The default
     topic set is in src/ros/recorder_params.cpp (README, "Recording"); pass `topics` as a YAML
     list to record others, e.g. topics:="[scan, /tf, odom]". -->
<launch>
  <arg name="manager"/>
  <arg name="bag"/>
  <arg name="topics" default="" doc="YAML list of topics; empty = the default set"/>
  <arg name="compression" default="lz4" doc="lz4 | bz2 | none"/>
  <node pkg="nodelet" type="nodelet" name="recorder" args="load entropy_explorer/Recorder $(arg manager) --no-bond"
        required="true" output="screen">
    <param name="bag" value="$(arg bag)"/>
    <param name="compression" value="$(arg compression)"/>
    <rosparam if="$(eval arg('topics') != '')" param="topics" subst_value="true">$(arg topics)</rosparam>
  </node>
</launch>
