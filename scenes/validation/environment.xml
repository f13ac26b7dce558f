<?xml version="1.0" encoding="utf-8"?>
<!--
  Validation scene with an environment light, Mitsuba 3 half. Twin of
  environment.toml (illum) in this folder: the two files describe the same
  scene and must be kept identical in every respect
  (scripts/validate-mitsuba.sh environment renders both and compares them
  with `illum compare-images`). Units: metres, y up; the camera looks along
  -z, so world +x is on the right of the image. Camera, floor, spheres and
  BSDFs are those of direct.xml.

  - Camera: eye (0, 2, 6.5), look at (0, 0.7, 0), up +y, vertical fov 40 deg
    (fov_axis y = illum's fov), 320x240, box filter (a pixel is the plain
    mean of its samples), independent sampler.
  - Floor: 10 m x 10 m diffuse rectangle at y = 0, normal +y.
  - Spheres (radius 0.7): diffuse; roughconductor Cu (Beckmann, alpha 0.2);
    roughconductor Au (GGX, alpha 0.3).
  - Light: only the envmap, no to_world (identity: Mitsuba's
    u = atan2(x, -z) / 2 pi, v = arccos(y) / pi, as illum's). Its file is
    scenes/validation/sky.pfm (scripts/gen-sky.py), which illum looks up by
    nearest texel, replicated 8 x 8 by `scripts/mitsuba-images.py envmap`
    into target/validation/sky-mitsuba.exr: Mitsuba 3.9's envmap always
    interpolates bilinearly (it has no filter_type parameter), and the
    replicated map gives it the same radiance except in bands 1/8 texel
    wide along the texel edges. scripts/validate-mitsuba.sh writes it.
  - hide_emitters false (default): the envmap is seen behind the scene.
  - Integrator: direct, default emitter_samples = bsdf_samples = 1 (MIS).
  The floor rectangle: to_world maps local (u, v, 0), u, v in [-1, 1], to
  c + u a + v b; the matrix columns are a, b, n, c with n = normalize(a x b),
  the front side (the <matrix> value is row-major).
  Parameters: spp (default 64), envmap (the map's path, relative to this
  file); render.py sets spp from its own spp option.
-->
<scene version="3.0.0">
    <default name="spp" value="64"/>
    <default name="envmap" value="../../target/validation/sky-mitsuba.exr"/>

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

    <!-- environment: radiance = scale x map, in W/(m² sr) -->
    <emitter type="envmap">
        <string name="filename" value="$envmap"/>
        <float name="scale" value="1"/>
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
</scene>
