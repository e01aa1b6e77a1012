//VTK::System::Dec
// SPDX-License-Identifier: BSD-3-Clause
//
// vtkOctreeVolumeMapper draws its cast image with this fragment shader over one full-viewport
// quad (vtkOpenGLQuadHelper's default vertex shader supplies texCoord in [0, 1]).
//
// colorTexture: the premultiplied RGBA image, one texel per cast pixel.
// depthTexture: the window depth of each pixel's first hit (written only when writeDepth is on,
//               i.e. in First Hit mode; the translucent modes leave the depth buffer alone).
// partTexture:  one texel per 16 x 16 tile of cast pixels, 1 where the tile belongs to this
//               mapper's image part (ov::ImagePartOfTile decides, on the CPU); all 1 with one part.
// clearPass:    instead of the image, write transparent black over the tiles of the other parts
//               (replication groups: other geometry there is counted by the member casting them).

//VTK::Output::Dec

in vec2 texCoord;

uniform sampler2D colorTexture;
uniform sampler2D depthTexture;
uniform sampler2D partTexture;
uniform vec2 tileCount; // cast image size / 16
uniform int writeDepth;
uniform int clearPass;

void main()
{
  ivec2 tile = ivec2(floor(texCoord * tileCount));
  bool mine = texelFetch(partTexture, tile, 0).r > 0.5;
  if (clearPass != 0)
  {
    if (mine)
    {
      discard;
    }
    gl_FragData[0] = vec4(0.0);
    gl_FragDepth = gl_FragCoord.z;
    return;
  }
  vec4 color = texture(colorTexture, texCoord);
  if (!mine || color.a <= 0.0)
  {
    discard;
  }
  gl_FragData[0] = color;
  gl_FragDepth = writeDepth != 0 ? texture(depthTexture, texCoord).r : gl_FragCoord.z;
}
