<?xml version="1.0"?>
<!-- From Drake (https://github.com/RobotLocomotion/drake), multibody/parsing/test/
     detail_urdf_parser_test.cc, test BushingParsing: `good_bushing_model`, verbatim.
     Copyright 2012-2025 Robot Locomotion Group @ CSAIL. All rights reserved.
     BSD-3-Clause: see DRAKE-LICENSE.TXT in this directory. Note: it uses the
     drake: prefix without declaring xmlns:drake, and links without <inertial>. -->
    <robot name="bushing_test">
        <link name='A'/>
        <link name='C'/>
        <frame name="frameA" link="A" rpy="0 0 0" xyz="0 0 0"/>
        <frame name="frameC" link="C" rpy="0 0 0" xyz="0 0 0"/>
        <drake:linear_bushing_rpy>
            <drake:bushing_frameA name="frameA"/>
            <drake:bushing_frameC name="frameC"/>
            <drake:bushing_torque_stiffness value="1 2 3"/>
            <drake:bushing_torque_damping   value="4 5 6"/>
            <drake:bushing_force_stiffness  value="7 8 9"/>
            <drake:bushing_force_damping    value="10 11 12"/>
        </drake:linear_bushing_rpy>
    </robot>
