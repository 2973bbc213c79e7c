// What a mesh file must pass before assimp reads it. Assimp trusts a file's declared sizes and
// parses nested structures recursively (a glTF or FBX file nested 10^5 deep overflows its stack),
// so each format obscura hands to assimp is checked here first, in time and memory linear in the
// file: glTF 2.0 (.gltf, .glb: chunk, buffer, buffer view and accessor sizes, JSON nesting), FBX
// (binary node records and array sizes, ascii nesting and array counts) and OBJ (which declares no
// sizes: its MTL libraries must not have statements before their first material, which crash
// assimp). PLY never reaches assimp (scene/ply_reader.h).
#pragma once

#include <string>
#include <string_view>

namespace obscura {

// Extensions obscura reads as mesh files, lower case with the dot: .obj .ply .gltf .glb .fbx.
bool is_mesh_extension(const std::string& extension);
// ".obj, .ply, .gltf, .glb, .fbx", for messages.
std::string mesh_extension_list();

// Throws InputError naming `path` when `extension` is not a mesh extension or the file's
// structure or declared sizes do not fit in what it holds. `extension` is lower case.
void check_mesh_file(const std::string& path, const std::string& extension);

// The same checks on bytes already read; `dir` resolves a .gltf file's external buffers.
void check_gltf(std::string_view json, const std::string& dir, const std::string& file);
void check_glb(std::string_view bytes, const std::string& file);
void check_fbx(std::string_view bytes, const std::string& file);
// An OBJ file's `mtllib` libraries (found relative to `dir`; missing ones are assimp's warning).
void check_obj(std::string_view bytes, const std::string& dir);

}  // namespace obscura
