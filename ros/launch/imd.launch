<!-- imd's live labeller (docs/ros.md):
       ROS_PACKAGE_PATH=build/ros-package:$ROS_PACKAGE_PATH roslaunch imd imd.launch model:=MODEL events:=/dvs/events
     Each argument is the node's parameter of the same name; imd run's further options go in
     `options`. -->
<launch>
  <arg name="model" doc="a model folder from imd train" />
  <arg name="events" default="events" doc="dvs_msgs/EventArray, prophesee_event_msgs/EventArray or event_camera_msgs/EventPacket" />
  <arg name="joints" default="joint_states" doc="sensor_msgs/JointState (velocity encoders or auto)" />
  <arg name="imu" default="imu" doc="sensor_msgs/Imu (velocity gyro or auto)" />
  <arg name="velocity" default="auto" doc="auto (the first kind of motion message to arrive), encoders or gyro" />
  <arg name="threshold" default="4.0" doc="T: Mahalanobis distance above which a flow event is independent motion" />
  <arg name="objects" default="auto" doc="auto (on; off with preset paper), on or off" />
  <arg name="preset" default="imd" doc="imd or paper" />
  <arg name="backend" default="auto" doc="corner stage: auto, vulkan or cpu" />
  <arg name="max_wait" default="0.1" doc="longest an event waits for the motion log, s of event time" />
  <arg name="options" default="" doc="further imd run options, e.g. '--fit-span 0.1 --evidence-z 2.5'" />
  <arg name="frame_id" default="camera" doc="frame of the published cloud and markers" />
  <arg name="flush_after" default="1.0" doc="s of wall time without input after which the stream is finished (0: never)" />
  <arg name="status_period" default="1.0" doc="s between status messages" />
  <arg name="queue_size" default="1000" doc="messages each subscription queues" />

  <node name="imd" pkg="imd" type="imd_ros_node" output="screen" required="true">
    <param name="model" value="$(arg model)" />
    <param name="events_topic" value="$(arg events)" />
    <param name="joints_topic" value="$(arg joints)" />
    <param name="imu_topic" value="$(arg imu)" />
    <param name="velocity" value="$(arg velocity)" />
    <param name="threshold" value="$(arg threshold)" />
    <param name="objects" value="$(arg objects)" />
    <param name="preset" value="$(arg preset)" />
    <param name="backend" value="$(arg backend)" />
    <param name="max_wait" value="$(arg max_wait)" />
    <param name="options" value="$(arg options)" type="str" />
    <param name="frame_id" value="$(arg frame_id)" />
    <param name="flush_after" value="$(arg flush_after)" />
    <param name="status_period" value="$(arg status_period)" />
    <param name="queue_size" value="$(arg queue_size)" />
  </node>
</launch>
