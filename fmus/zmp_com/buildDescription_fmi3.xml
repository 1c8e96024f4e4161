<?xml version="1.0" encoding="UTF-8"?>
<!-- Written by fmus/zmp_com/gen_model_descriptions.py.  Build description of the FMI 3.0
     FMU (sources/buildDescription.xml; the format is FMI 3.0's); fmpy compile /
     fmpy.build.build_platform_binary rebuild the binary from it.  fmi3_layer.c,
     fmu_model.c, gait_reference.c and pd_trajectory_core.c come from fmus/common/
     (flat in sources/). -->
<fmiBuildDescription fmiVersion="3.0">
  <BuildConfiguration modelIdentifier="zmp_com" description="shared library of the FMI 3.0 co-simulation interface">
    <SourceFileSet language="C99">
      <SourceFile name="fmi3_layer.c"/>
      <SourceFile name="fmu_model.c"/>
      <SourceFile name="gait_reference.c"/>
      <SourceFile name="pd_trajectory_core.c"/>
      <SourceFile name="zmp_com_vars.c"/>
      <SourceFile name="zmp_com_core.c"/>
      <SourceFile name="zmp_com_ff.c"/>
      <SourceFile name="zmp_com_params.c"/>
      <SourceFile name="zmp_com_plan.c"/>
      <SourceFile name="zmp_com_ik.c"/>
      <SourceFile name="zmp_com_preview.c"/>
    </SourceFileSet>
    <Library name="m" external="true" description="libm (floor, sqrt, sin, cos, acos, atan2)"/>
  </BuildConfiguration>
</fmiBuildDescription>
