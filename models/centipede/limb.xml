<mujoco model="centipede">
  <compiler angle="radian"/>

  <option timestep="0.0001" gravity="0 0 0" integrator="implicitfast"/>

  <statistic extent="8" center="2.5 0 6"/>

  <visual>
    <global offwidth="1280" offheight="960"/>
    <quality shadowsize="1024"/>
    <headlight ambient="0.35 0.35 0.35" diffuse="0.6 0.6 0.6"/>
  </visual>

  <asset>
    <texture type="skybox" colorspace="auto" name="skybox" builtin="gradient" rgb1="0.55 0.7 0.85" rgb2="0.05 0.08 0.12" width="256" height="1536"/>
    <texture type="2d" colorspace="auto" name="grid" builtin="checker" mark="edge" rgb1="0.22 0.26 0.3" rgb2="0.3 0.34 0.38" markrgb="0.6 0.6 0.6" width="300" height="300"/>
    <material name="grid" texture="grid" texuniform="true" reflectance="0.1"/>
  </asset>

  <worldbody>
    <geom name="floor" size="40 40 0.05" type="plane" contype="0" conaffinity="0" material="grid"/>
    <light name="key_light" pos="0 0 60" type="directional"/>
    <body name="trunk" pos="0 0 6" quat="0.5 0.5 0.5 0.5">
      <geom name="trunk_geom" size="2 0.75 1.5" pos="0 0 -1.5" type="box" contype="0" conaffinity="0" rgba="0.45 0.3 0.18 0.35" density="0"/>
      <site name="coxa_centre" size="0.04" rgba="1 1 0.2 1"/>
      <site name="dvc_q" size="0.02" pos="1 -1.21149 -0.141911" group="3"/>
      <site name="dvc_a_q" size="0.02" pos="0.893145 -0.0890555 -0.527387" group="3"/>
      <site name="dvc_1_r" size="0.02" pos="-0.347617 -0.258145 0.966501" group="3"/>
      <site name="dvc_2_q" size="0.02" pos="0.240474 0.24144 -0.9738" group="3"/>
      <site name="dvc_3_r" size="0.02" pos="-0.896026 -0.183047 0.489434" group="3"/>
      <site name="dvc_4_r" size="0.02" pos="-1.03008 -0.257032 -0.33271" group="3"/>
      <site name="rot_trp_r" size="0.02" pos="-0.311195 0.600385 -1.11157" group="3"/>
      <site name="pclx_r" size="0.02" pos="0.41449 0.295706 -1.12189" group="3"/>
      <site name="tcx_r" size="0.02" pos="0.155746 0.352805 -1.1995" group="3"/>
      <site name="tep_r" size="0.02" pos="-0.781783 0.42647 -0.653372" group="3"/>
      <site name="rot_tr_r" size="0.02" pos="-0.561994 0.339149 -0.903363" group="3"/>
      <site name="pct_1_r" size="0.02" pos="-0.617375 0.407677 0.989036" group="3"/>
      <site name="pct_2_r" size="0.02" pos="-0.511863 0.427152 0.988955" group="3"/>
      <site name="ret_cos_r" size="0.02" pos="0.0304025 1.3139 -1.60084" group="3"/>
      <site name="ret_trt_r" size="0.02" pos="-0.4954 -0.185446 -0.992352" group="3"/>
      <site name="ret_trs_r" size="0.02" pos="-0.668424 -0.224292 -1.29733" group="3"/>
      <site name="pr_tr_co_a_r" size="0.02" pos="-1.41577 1.36269 -0.325525" group="3"/>
      <site name="pr_tr_co_b_r" size="0.02" pos="-1.21635 1.37895 -0.881398" group="3"/>
      <site name="pr_cot_r" size="0.02" pos="-1.04869 -0.0830075 0.611765" group="3"/>
      <site name="lev_tr_a_r" size="0.02" pos="0.203943 -0.84027 -1.71697" group="3"/>
      <site name="lev_tr_b_r" size="0.02" pos="-0.636273 -0.83435 -1.5406" group="3"/>
      <body name="coxa">
        <inertial pos="0 0 0" mass="2" diaginertia="0.01152 0.01152 0.01152"/>
        <joint name="phi0" range="-0.8 0.8" axis="0 1 0"/>
        <geom name="coxa_geom" size="0.5" contype="0" conaffinity="0" rgba="0.78 0.55 0.25 0.45" density="0"/>
        <site name="dvc_r" size="0.02" pos="1 1.21149 0.141911" group="3"/>
        <site name="dvc_a_r" size="0.02" pos="1.03722 0.0890555 0.00423285" group="3"/>
        <site name="dvc_1_q" size="0.02" pos="0.118166 0.258145 1.02029" group="3"/>
        <site name="dvc_2_r" size="0.02" pos="0.388912 -0.24144 -0.924587" group="3"/>
        <site name="dvc_3_q" size="0.02" pos="-0.62974 0.183047 0.803639" group="3"/>
        <site name="dvc_4_q" size="0.02" pos="-0.963449 0.257032 0.493481" group="3"/>
        <site name="rot_trp_q" size="0.02" pos="-1.1179 -0.600385 -0.287601" group="3"/>
        <site name="pclx_q" size="0.02" pos="-0.86407 -0.295706 -0.826929" group="3"/>
        <site name="tcx_q" size="0.02" pos="-1.05863 -0.352805 -0.585102" group="3"/>
        <site name="tep_q" size="0.02" pos="-0.970071 -0.42647 -0.311515" group="3"/>
        <site name="rot_tr_q" size="0.02" pos="-1.01072 -0.339149 -0.332176" group="3"/>
        <site name="pct_1_q" size="0.02" pos="0.581335 -0.407677 1.01064" group="3"/>
        <site name="pct_2_q" size="0.02" pos="0.467767 -0.427152 1.01056" group="3"/>
        <site name="ret_cos_q" size="0.02" pos="-1.56836 -1.3139 0.322289" group="3"/>
        <site name="ret_trt_q" size="0.02" pos="-1.08405 0.185446 -0.234573" group="3"/>
        <site name="ret_trs_q" size="0.02" pos="-1.25416 0.224292 0.746285" group="3"/>
        <site name="pr_tr_co_a_q" size="0.02" pos="-0.251038 -1.36269 1.43086" group="3"/>
        <site name="pr_tr_co_b_q" size="0.02" pos="-0.737485 -1.37895 1.30862" group="3"/>
        <site name="pr_cot_q" size="0.02" pos="0.197269 0.0830075 1.19795" group="3"/>
        <site name="co_fe_E_q" size="0.02" pos="0.0376764 0.527066 -0.640005" group="3"/>
        <site name="fl_un_tr_E_q" size="0.02" pos="0.224277 0.815611 -0.215385" group="3"/>
        <site name="co_fe_r" size="0.02" pos="0.0635765 -1.2248 0.112898" group="3"/>
        <site name="fl_un_tr_q" size="0.02" pos="0.198755 1.05407 0.245011" group="3"/>
        <site name="lev_tr_co_r" size="0.02" pos="0.0711875 -0.719824 0.757864" group="3"/>
        <site name="dep_tr_q" size="0.02" pos="0.0239739 0.988232 -0.306621" group="3"/>
        <body name="prefemur">
          <inertial pos="0 0 0.5709" mass="2" diaginertia="0.219085 0.219085 0.0036"/>
          <joint name="phi1" range="-1.6 1.6" axis="-1 0 0"/>
          <geom name="prefemur_geom" size="0.5 0.5709" pos="0 0 0.5709" quat="0 1 0 0" type="capsule" contype="0" conaffinity="0" rgba="0.78 0.55 0.25 0.45" density="0"/>
          <site name="lev_tr_a_q" size="0.02" pos="0.6 0.3 0.2" group="3"/>
          <site name="lev_tr_b_q" size="0.02" pos="-0.6 0.3 0.2" group="3"/>
          <site name="fl_ti_E_q" size="0.02" pos="0.0877685 0.763767 0.457938" group="3"/>
          <site name="fl_un_p_fe_E_q" size="0.02" pos="-0.0680835 1.04011 0.808085" group="3"/>
          <site name="dep_fe_E_q" size="0.02" pos="-0.00899205 0.92289 0.573084" group="3"/>
          <site name="pr_fe_E_q" size="0.02" pos="-0.0317156 0.365423 0.185806" group="3"/>
          <site name="pr_fe_r" size="0.02" pos="-0.0283936 -0.915565 1.5816" group="3"/>
          <site name="fl_ti_q" size="0.02" pos="0.084868 1.11729 0.882911" group="3"/>
          <site name="fl_un_p_fe_q" size="0.02" pos="-0.0683525 1.5816 1.47245" group="3"/>
          <site name="lev_tr_co_q" size="0.02" pos="-0.0711875 -0.175958 1.03031" group="3"/>
          <site name="dep_fe_r" size="0.02" pos="-0.0246645 -0.98957 0.72104" group="3"/>
          <site name="dep_tr_r" size="0.02" pos="-0.0239739 1.01008 0.224415" group="3"/>
          <body name="femur" pos="0 0 1.1418">
            <inertial pos="0 0 0.55575" mass="2.5" diaginertia="0.259632 0.259632 0.0045"/>
            <joint name="phi2" range="-1.6 1.6" axis="-1 0 0"/>
            <geom name="femur_geom" size="0.5 0.55575" pos="0 0 0.55575" quat="0 1 0 0" type="capsule" contype="0" conaffinity="0" rgba="0.78 0.55 0.25 0.45" density="0"/>
            <site name="pr_ta_E_q" size="0.02" pos="0.091774 0.781485 2.17473" group="3"/>
            <site name="fl_ta_E_q" size="0.02" pos="0.000821425 1.15707 1.29306" group="3"/>
            <site name="pr_ta_l_E_q" size="0.02" pos="0.000901385 1.02159 1.15797" group="3"/>
            <site name="fl_un_fe_E_q" size="0.02" pos="0.0220984 1.13237 1.43987" group="3"/>
            <site name="dep_fe_E_r" size="0.02" pos="0.00899205 1.05286 0.258186" group="3"/>
            <site name="co_fe_E_r" size="0.02" pos="-0.0376764 1.27514 -0.227215" group="3"/>
            <site name="fl_un_tr_E_r" size="0.02" pos="-0.224277 1.10768 -0.333195" group="3"/>
            <site name="pr_fe_E_r" size="0.02" pos="0.0317156 0.729962 -0.717366" group="3"/>
            <site name="co_fe_q" size="0.02" pos="-0.0635765 -0.659162 0.558438" group="3"/>
            <site name="fl_ta_q" size="0.02" pos="-0.0219386 1.05518 2.13809" group="3"/>
            <site name="pr_ta_l_q" size="0.02" pos="0 1.10249 1.98105" group="3"/>
            <site name="pr_ta_q" size="0.02" pos="0.0787255 0.339647 2.50316" group="3"/>
            <site name="pr_fe_q" size="0.02" pos="0.0283936 -0.707591 0.728693" group="3"/>
            <site name="fl_un_tr_r" size="0.02" pos="-0.198755 0.927379 0.0267866" group="3"/>
            <site name="fl_un_fe_q" size="0.02" pos="-0.00965355 0.903944 2.27285" group="3"/>
            <site name="dep_fe_q" size="0.02" pos="0.0246645 -1.00978 0.369647" group="3"/>
            <body name="tibia" pos="0 0 1.1115">
              <inertial pos="0 0 0.4329" mass="1.7" diaginertia="0.107725 0.107725 0.00306"/>
              <joint name="phi3" range="-1.6 1.6" axis="-1 0 0"/>
              <geom name="tibia_geom" size="0.5 0.4329" pos="0 0 0.4329" quat="0 1 0 0" type="capsule" contype="0" conaffinity="0" rgba="0.78 0.55 0.25 0.45" density="0"/>
              <site name="re_ti_E_q" size="0.02" pos="0.103921 1.09349 0.515409" group="3"/>
              <site name="fl_ti_E_r" size="0.02" pos="-0.0877685 1.1944 0.276948" group="3"/>
              <site name="re_ti_l_q" size="0.02" pos="0.13267 1.18771 0.996602" group="3"/>
              <site name="fl_ti_r" size="0.02" pos="-0.084868 0.865214 0.522851" group="3"/>
              <body name="tarsus" pos="0 0 0.8658">
                <inertial pos="0 0 0.70595" mass="1" diaginertia="0.167022 0.167022 0.0018"/>
                <joint name="phi4" range="-1.6 1.6" axis="-1 0 0"/>
                <geom name="tarsus_geom" size="0.5 0.70595" pos="0 0 0.70595" quat="0 1 0 0" type="capsule" contype="0" conaffinity="0" rgba="0.78 0.55 0.25 0.45" density="0"/>
                <site name="tip" size="0.05" pos="0 0 1.4119" rgba="1 0.2 0.2 1"/>
                <site name="pr_ta_E_r" size="0.02" pos="-0.091774 0.656901 0.326388" group="3"/>
                <site name="re_ti_E_r" size="0.02" pos="-0.103921 0.865159 0.754979" group="3"/>
                <site name="fl_ta_E_r" size="0.02" pos="-0.000821425 0.720869 0.50643" group="3"/>
                <site name="pr_ta_l_E_r" size="0.02" pos="-0.000901385 0.975674 0.0580559" group="3"/>
                <site name="fl_un_p_fe_E_r" size="0.02" pos="0.0680835 0.95904 0.473815" group="3"/>
                <site name="fl_un_fe_E_r" size="0.02" pos="-0.0220984 0.70645 0.458233" group="3"/>
                <site name="re_ti_l_r" size="0.02" pos="-0.13267 0.356182 1.14057" group="3"/>
                <site name="fl_ta_r" size="0.02" pos="0.0219386 -0.168393 0.766063" group="3"/>
                <site name="pr_ta_l_r" size="0.02" pos="0 0.0698035 0.750858" group="3"/>
                <site name="pr_ta_r" size="0.02" pos="-0.0787255 -0.0277689 0.583869" group="3"/>
                <site name="fl_un_p_fe_r" size="0.02" pos="0.0683525 0.135853 0.776117" group="3"/>
                <site name="fl_un_fe_r" size="0.02" pos="0.00965355 -0.200006 0.710671" group="3"/>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <tendon>
    <spatial name="dvc" width="0.012" stiffness="20" damping="26.698" rgba="0.35 0.55 0.85 0.8" springlength="2.43956">
      <site site="dvc_q"/>
      <site site="dvc_r"/>
    </spatial>
    <spatial name="dvc_a" width="0.012" stiffness="20" damping="26.698" rgba="0.35 0.55 0.85 0.8" springlength="0.578879">
      <site site="dvc_a_q"/>
      <site site="dvc_a_r"/>
    </spatial>
    <spatial name="dvc_1" width="0.012" stiffness="20" damping="26.698" rgba="0.35 0.55 0.85 0.8" springlength="0.697426">
      <site site="dvc_1_q"/>
      <site site="dvc_1_r"/>
    </spatial>
    <spatial name="dvc_2" width="0.012" stiffness="20" damping="26.698" rgba="0.35 0.55 0.85 0.8" springlength="0.507571">
      <site site="dvc_2_q"/>
      <site site="dvc_2_r"/>
    </spatial>
    <spatial name="dvc_3" width="0.012" stiffness="20" damping="26.698" rgba="0.35 0.55 0.85 0.8" springlength="0.551051">
      <site site="dvc_3_q"/>
      <site site="dvc_3_r"/>
    </spatial>
    <spatial name="dvc_4" width="0.012" stiffness="20" damping="26.698" rgba="0.35 0.55 0.85 0.8" springlength="0.975343">
      <site site="dvc_4_q"/>
      <site site="dvc_4_r"/>
    </spatial>
    <spatial name="rot_trp" width="0.012" stiffness="20" damping="26.698" rgba="0.35 0.55 0.85 0.8" springlength="1.6648">
      <site site="rot_trp_q"/>
      <site site="rot_trp_r"/>
    </spatial>
    <spatial name="pclx" width="0.012" stiffness="20" damping="26.698" rgba="0.35 0.55 0.85 0.8" springlength="1.43927">
      <site site="pclx_q"/>
      <site site="pclx_r"/>
    </spatial>
    <spatial name="tcx" width="0.012" stiffness="20" damping="26.698" rgba="0.35 0.55 0.85 0.8" springlength="1.533">
      <site site="tcx_q"/>
      <site site="tcx_r"/>
    </spatial>
    <spatial name="tep" width="0.012" stiffness="20" damping="26.698" rgba="0.35 0.55 0.85 0.8" springlength="0.937989">
      <site site="tep_q"/>
      <site site="tep_r"/>
    </spatial>
    <spatial name="rot_tr" width="0.012" stiffness="20" damping="26.698" rgba="0.35 0.55 0.85 0.8" springlength="0.993832">
      <site site="rot_tr_q"/>
      <site site="rot_tr_r"/>
    </spatial>
    <spatial name="pct_1" width="0.012" stiffness="20" damping="26.698" rgba="0.35 0.55 0.85 0.8" springlength="1.44989">
      <site site="pct_1_q"/>
      <site site="pct_1_r"/>
    </spatial>
    <spatial name="pct_2" width="0.012" stiffness="20" damping="26.698" rgba="0.35 0.55 0.85 0.8" springlength="1.29999">
      <site site="pct_2_q"/>
      <site site="pct_2_r"/>
    </spatial>
    <spatial name="ret_cos" width="0.012" stiffness="20" damping="26.698" rgba="0.35 0.55 0.85 0.8" springlength="3.62764">
      <site site="ret_cos_q"/>
      <site site="ret_cos_r"/>
    </spatial>
    <spatial name="ret_trt" width="0.012" stiffness="20" damping="26.698" rgba="0.35 0.55 0.85 0.8" springlength="1.02873">
      <site site="ret_trt_q"/>
      <site site="ret_trt_r"/>
    </spatial>
    <spatial name="ret_trs" width="0.012" stiffness="20" damping="26.698" rgba="0.35 0.55 0.85 0.8" springlength="2.17272">
      <site site="ret_trs_q"/>
      <site site="ret_trs_r"/>
    </spatial>
    <spatial name="pr_tr_co_a" width="0.012" stiffness="20" damping="26.698" rgba="0.35 0.55 0.85 0.8" springlength="3.44517">
      <site site="pr_tr_co_a_q"/>
      <site site="pr_tr_co_a_r"/>
    </spatial>
    <spatial name="pr_tr_co_b" width="0.012" stiffness="20" damping="26.698" rgba="0.35 0.55 0.85 0.8" springlength="3.55408">
      <site site="pr_tr_co_b_q"/>
      <site site="pr_tr_co_b_r"/>
    </spatial>
    <spatial name="pr_cot" width="0.012" stiffness="20" damping="26.698" rgba="0.35 0.55 0.85 0.8" springlength="1.38694">
      <site site="pr_cot_q"/>
      <site site="pr_cot_r"/>
    </spatial>
    <spatial name="lev_tr_a" width="0.024" stiffness="20" damping="26.698" rgba="0.9 0.15 0.15 1" springlength="2.26536">
      <site site="lev_tr_a_q"/>
      <site site="lev_tr_a_r"/>
    </spatial>
    <spatial name="lev_tr_b" width="0.024" stiffness="20" damping="26.698" rgba="0.9 0.15 0.15 1" springlength="2.07792">
      <site site="lev_tr_b_q"/>
      <site site="lev_tr_b_r"/>
    </spatial>
    <spatial name="pr_ta_E" width="0.012" stiffness="9" damping="18.879" rgba="0.35 0.55 0.85 0.8" springlength="0.256594">
      <site site="pr_ta_E_q"/>
      <site site="pr_ta_E_r"/>
    </spatial>
    <spatial name="re_ti_E" width="0.012" stiffness="9" damping="18.879" rgba="0.35 0.55 0.85 0.8" springlength="1.14768">
      <site site="re_ti_E_q"/>
      <site site="re_ti_E_r"/>
    </spatial>
    <spatial name="fl_ta_E" width="0.012" stiffness="9" damping="18.879" rgba="0.35 0.55 0.85 0.8" springlength="1.26806">
      <site site="fl_ta_E_q"/>
      <site site="fl_ta_E_r"/>
    </spatial>
    <spatial name="pr_ta_l_E" width="0.012" stiffness="9" damping="18.879" rgba="0.35 0.55 0.85 0.8" springlength="0.878587">
      <site site="pr_ta_l_E_q"/>
      <site site="pr_ta_l_E_r"/>
    </spatial>
    <spatial name="fl_ti_E" width="0.012" stiffness="5" damping="24.615" rgba="0.35 0.55 0.85 0.8" springlength="2.12385">
      <site site="fl_ti_E_q"/>
      <site site="fl_ti_E_r"/>
    </spatial>
    <spatial name="fl_un_p_fe_E" width="0.012" stiffness="9" damping="18.879" rgba="0.35 0.55 0.85 0.8" springlength="2.78934">
      <site site="fl_un_p_fe_E_q"/>
      <site site="fl_un_p_fe_E_r"/>
    </spatial>
    <spatial name="fl_un_fe_E" width="0.012" stiffness="9" damping="18.879" rgba="0.35 0.55 0.85 0.8" springlength="1.08384">
      <site site="fl_un_fe_E_q"/>
      <site site="fl_un_fe_E_r"/>
    </spatial>
    <spatial name="dep_fe_E" width="0.012" stiffness="10" damping="29.85" rgba="0.35 0.55 0.85 0.8" springlength="0.837246">
      <site site="dep_fe_E_q"/>
      <site site="dep_fe_E_r"/>
    </spatial>
    <spatial name="co_fe_E" width="0.012" stiffness="11" damping="29.85" rgba="0.35 0.55 0.85 0.8" springlength="1.72686">
      <site site="co_fe_E_q"/>
      <site site="co_fe_E_r"/>
    </spatial>
    <spatial name="fl_un_tr_E" width="0.012" stiffness="11" damping="29.85" rgba="0.35 0.55 0.85 0.8" springlength="1.15545">
      <site site="fl_un_tr_E_q"/>
      <site site="fl_un_tr_E_r"/>
    </spatial>
    <spatial name="pr_fe_E" width="0.012" stiffness="10" damping="29.85" rgba="0.35 0.55 0.85 0.8" springlength="0.44029">
      <site site="pr_fe_E_q"/>
      <site site="pr_fe_E_r"/>
    </spatial>
    <spatial name="co_fe" width="0.012" stiffness="11" damping="29.85" rgba="0.35 0.55 0.85 0.8" springlength="1.6899">
      <site site="co_fe_q"/>
      <site site="co_fe_r"/>
    </spatial>
    <spatial name="re_ti_l" width="0.012" stiffness="9" damping="18.879" rgba="0.35 0.55 0.85 0.8" springlength="1.33472">
      <site site="re_ti_l_q"/>
      <site site="re_ti_l_r"/>
    </spatial>
    <spatial name="fl_ta" width="0.012" stiffness="9" damping="18.879" rgba="0.35 0.55 0.85 0.8" springlength="1.3658">
      <site site="fl_ta_q"/>
      <site site="fl_ta_r"/>
    </spatial>
    <spatial name="pr_ta_l" width="0.012" stiffness="9" damping="18.879" rgba="0.35 0.55 0.85 0.8" springlength="1.27461">
      <site site="pr_ta_l_q"/>
      <site site="pr_ta_l_r"/>
    </spatial>
    <spatial name="pr_ta" width="0.012" stiffness="9" damping="18.879" rgba="0.35 0.55 0.85 0.8" springlength="0.403918">
      <site site="pr_ta_q"/>
      <site site="pr_ta_r"/>
    </spatial>
    <spatial name="pr_fe" width="0.012" stiffness="10" damping="29.85" rgba="0.35 0.55 0.85 0.8" springlength="0.360472">
      <site site="pr_fe_q"/>
      <site site="pr_fe_r"/>
    </spatial>
    <spatial name="fl_ti" width="0.012" stiffness="5" damping="24.615" rgba="0.35 0.55 0.85 0.8" springlength="1.91747">
      <site site="fl_ti_q"/>
      <site site="fl_ti_r"/>
    </spatial>
    <spatial name="fl_un_p_fe" width="0.012" stiffness="9" damping="18.879" rgba="0.35 0.55 0.85 0.8" springlength="2.82466">
      <site site="fl_un_p_fe_q"/>
      <site site="fl_un_p_fe_r"/>
    </spatial>
    <spatial name="fl_un_tr" width="0.012" stiffness="11" damping="29.85" rgba="0.35 0.55 0.85 0.8" springlength="1.01344">
      <site site="fl_un_tr_q"/>
      <site site="fl_un_tr_r"/>
    </spatial>
    <spatial name="fl_un_fe" width="0.012" stiffness="9" damping="18.879" rgba="0.35 0.55 0.85 0.8" springlength="1.17958">
      <site site="fl_un_fe_q"/>
      <site site="fl_un_fe_r"/>
    </spatial>
    <spatial name="lev_tr_co" width="0.012" stiffness="10" damping="26.698" rgba="0.35 0.55 0.85 0.8" springlength="0.624731">
      <site site="lev_tr_co_q"/>
      <site site="lev_tr_co_r"/>
    </spatial>
    <spatial name="dep_fe" width="0.012" stiffness="10" damping="29.85" rgba="0.35 0.55 0.85 0.8" springlength="0.792203">
      <site site="dep_fe_q"/>
      <site site="dep_fe_r"/>
    </spatial>
    <spatial name="dep_tr" width="0.012" stiffness="10" damping="26.698" rgba="0.35 0.55 0.85 0.8" springlength="0.533644">
      <site site="dep_tr_q"/>
      <site site="dep_tr_r"/>
    </spatial>
  </tendon>

  <actuator>
    <general name="lev_tr_a_tension" tendon="lev_tr_a" ctrlrange="0 600" ctrllimited="true" gear="-1"/>
    <general name="lev_tr_b_tension" tendon="lev_tr_b" ctrlrange="0 600" ctrllimited="true" gear="-1"/>
  </actuator>
</mujoco>
