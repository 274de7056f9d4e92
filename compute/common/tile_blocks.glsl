// Which 8 x 8 pixel block of the tile a render workgroup shades (DispatchParams: blocksX,
// blockCount, rows): workgroup (x, y) takes block x * rows + y, false past the tile's last block.
#ifndef VKM_TILE_BLOCKS_GLSL
#define VKM_TILE_BLOCKS_GLSL

bool tileBlock(DispatchParams p, out uvec2 block) {
  uint b = gl_WorkGroupID.x * p.rows + gl_WorkGroupID.y;
  block = uvec2(b % p.blocksX, b / p.blocksX) * uvec2(VKM_WORKGROUP_X, VKM_WORKGROUP_Y);
  return b < p.blockCount;
}

#endif
