// Corpus replay driver: the g++ build of every fuzz harness. Runs
// LLVMFuzzerTestOneInput once on every file named on the command line (a
// folder: on every file in it), so the test suite replays the committed
// corpus and every regression input without libFuzzer. With
// GRANULO_FUZZ=ON (clang) the harnesses link libFuzzer's main instead.

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size);

int main(int argc, char **argv)
{
  std::vector<std::filesystem::path> inputs;
  for (int i = 1; i < argc; ++i)
    {
      const std::filesystem::path p(argv[i]);
      if (std::filesystem::is_directory(p))
        for (const auto &e : std::filesystem::directory_iterator(p))
          if (e.is_regular_file())
            inputs.push_back(e.path());
      if (std::filesystem::is_regular_file(p))
        inputs.push_back(p);
    }
  if (inputs.empty())
    {
      std::fprintf(stderr, "usage: %s CORPUS_FOLDER_OR_FILE...\n", argv[0]);
      return 2;
    }
  for (const auto &p : inputs)
    {
      std::ifstream     in(p, std::ios::binary);
      const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t *>(bytes.data()), bytes.size());
    }
  std::printf("replayed %zu inputs\n", inputs.size());
  return 0;
}
