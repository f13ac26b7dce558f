<?xml version="1.0" encoding="utf-8"?>
<!--
  Validation scene, Mitsuba 3 half. Twin of direct.toml (illum) in this
  folder: the two files describe the same scene and must be kept identical in
  every respect (scripts/validate-mitsuba.sh renders both and compares them
  with `illum compare-images`). Units: metres, y up; the camera looks along
  -z, so world +x is on the right of the image.

  - Camera: eye (0, 2, 6.5), look at (0, 0.7, 0), up +y, vertical fov 40 deg
    (fov_axis y = illum's fov), 320x240, box filter (a pixel is the plain
    mean of its samples), independent sampler.
  - Floor: 10 m x 10 m diffuse rectangle at y = 0, normal +y.
  - Spheres (radius 0.7): diffuse; roughconductor Cu (Beckmann, alpha 0.2);
    roughconductor Au (GGX, alpha 0.3). Mitsuba's roughconductor uses
    Smith's G (illum: shadowing = "smith").
  - Lights: point; spot with beam_width = cutoff_angle (a hard edge, like
    illum's spot with inner_angle = outer_angle and exponent 0); area
    emitter on a one-sided rectangle facing down (out of the camera's view).
  - Integrator: direct, default emitter_samples = bsdf_samples = 1 (MIS).
  Every rectangle: to_world maps local (u, v, 0), u, v in [-1, 1], to
  c + u a + v b; the matrix columns are a, b, n, c with n = normalize(a x b),
  the front side (the <matrix> value is row-major).
  Parameter: spp (default 64), e.g. render.py direct.xml --spp 4096.
-->
<scene version="3.0.0">
    <default name="spp" value="64"/>

    <integrator type="direct"/>

    <sensor type="perspective">
        <float name="fov" value="40"/>
        <string name="fov_axis" value="y"/>
        <transform name="to_world">
            <lookat origin="0, 2, 6.5" target="0, 0.7, 0" up="0, 1, 0"/>
        </transform>
        <sampler type="independent">
            <integer name="sample_count" value="$spp"/>
        </sampler>
        <film type="hdrfilm">
            <integer name="width" value="320"/>
            <integer name="height" value="240"/>
            <string name="pixel_format" value="rgb"/>
            <string name="component_format" value="float32"/>
            <rfilter type="box"/>
        </film>
    </sensor>

    <bsdf type="diffuse" id="floor_bsdf">
        <rgb name="reflectance" value="0.55, 0.6, 0.5"/>
    </bsdf>
    <bsdf type="diffuse" id="clay">
        <rgb name="reflectance" value="0.7, 0.25, 0.2"/>
    </bsdf>
    <bsdf type="roughconductor" id="copper">
        <string name="material" value="Cu"/>
        <string name="distribution" value="beckmann"/>
        <float name="alpha" value="0.2"/>
    </bsdf>
    <bsdf type="roughconductor" id="gold">
        <string name="material" value="Au"/>
        <string name="distribution" value="ggx"/>
        <float name="alpha" value="0.3"/>
    </bsdf>
    <bsdf type="diffuse" id="emitter">
        <rgb name="reflectance" value="0, 0, 0"/>
    </bsdf>

    <!-- point light, intensity in W/sr -->
    <emitter type="point">
        <point name="position" value="-3, 4, 3"/>
        <rgb name="intensity" value="30, 28, 24"/>
    </emitter>

    <!-- spot light: intensity on the axis in W/sr, hard edge at 25 deg -->
    <emitter type="spot">
        <transform name="to_world">
            <lookat origin="3, 5, 2" target="1, 0, 0.3" up="0, 1, 0"/>
        </transform>
        <rgb name="intensity" value="50, 40, 25"/>
        <float name="cutoff_angle" value="25"/>
        <float name="beam_width" value="25"/>
    </emitter>

    <!-- floor: corners (-5, 0, 5) (5, 0, 5) (-5, 0, -5) (5, 0, -5), normal +y:
         a = (5, 0, 0), b = (0, 0, -5), n = (0, 1, 0), c = 0 -->
    <shape type="rectangle" id="floor">
        <transform name="to_world">
            <matrix value="5 0 0 0  0 0 1 0  0 -5 0 0  0 0 0 1"/>
        </transform>
        <ref id="floor_bsdf"/>
    </shape>

    <shape type="sphere" id="clay_sphere">
        <point name="center" value="-1.7, 0.7, 0.3"/>
        <float name="radius" value="0.7"/>
        <ref id="clay"/>
    </shape>
    <shape type="sphere" id="copper_sphere">
        <point name="center" value="0, 0.7, -0.3"/>
        <float name="radius" value="0.7"/>
        <ref id="copper"/>
    </shape>
    <shape type="sphere" id="gold_sphere">
        <point name="center" value="1.7, 0.7, 0.3"/>
        <float name="radius" value="0.7"/>
        <ref id="gold"/>
    </shape>

    <!-- area light: 1.5 m x 1 m at y = 4, centre (0.5, 4, -2), normal -y:
         a = (0.75, 0, 0), b = (0, 0, 0.5), n = (0, -1, 0), c = (0.5, 4, -2);
         radiance in W/(m² sr) -->
    <shape type="rectangle" id="area_light">
        <transform name="to_world">
            <matrix value="0.75 0 0 0.5  0 0 -1 4  0 0.5 0 -2  0 0 0 1"/>
        </transform>
        <ref id="emitter"/>
        <emitter type="area">
            <rgb name="radiance" value="6, 6, 7.5"/>
        </emitter>
    </shape>
</scene>
