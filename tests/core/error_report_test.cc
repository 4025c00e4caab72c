// run_reporting_errors: exit codes, and each message reaches stderr as ONE
// write, so that another process's output (mpirun's abort notice) cannot
// land between "granulo: error: " and the message (cli.fit_mpi failed so
// on a busy machine: "granulo: error: ------" then mpirun's block, then
// the message on a line of its own).

#include <granulo/core/command.h>
#include <granulo/core/input_error.h>

#include <gtest/gtest.h>

#include <functional>
#include <iostream>
#include <stdexcept>
#include <streambuf>
#include <string>
#include <vector>

namespace
{
  // Records every chunk the stream hands over (xsputn) and every single
  // character (overflow) as a separate write, like an unbuffered stderr.
  class RecordingBuffer : public std::streambuf
  {
  public:
    std::vector<std::string> writes;

  protected:
    std::streamsize xsputn(const char *s, std::streamsize n) override
    {
      writes.emplace_back(s, static_cast<std::size_t>(n));
      return n;
    }
    int_type overflow(int_type c) override
    {
      if (!traits_type::eq_int_type(c, traits_type::eof()))
        writes.emplace_back(1, traits_type::to_char_type(c));
      return traits_type::not_eof(c);
    }
  };

  std::vector<std::string> writes_of(const std::function<int()> &body, int &rc)
  {
    RecordingBuffer buffer;
    std::streambuf *old = std::cerr.rdbuf(&buffer);
    rc                  = granulo::core::run_reporting_errors(body);
    std::cerr.rdbuf(old);
    return buffer.writes;
  }
} // namespace

TEST(ErrorReport, InputErrorIsOneWriteOfOneLine)
{
  int        rc = -1;
  const auto w  = writes_of([]() -> int { throw granulo::core::InputError("f.prm: bad entry"); }, rc);
  EXPECT_EQ(rc, 1);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_EQ(w[0], "granulo: error: f.prm: bad entry\n");
}

TEST(ErrorReport, SolveErrorIsOneWriteWithExitCode3)
{
  int        rc = -1;
  const auto w  = writes_of([]() -> int { throw granulo::core::SolveError("no convergence"); }, rc);
  EXPECT_EQ(rc, 3);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_EQ(w[0], "granulo: solve failed: no convergence\n");
}

TEST(ErrorReport, OtherExceptionIsOneWriteOfItsFirstLine)
{
  int        rc = -1;
  const auto w  = writes_of([]() -> int { throw std::runtime_error("first line\nsecond line"); }, rc);
  EXPECT_EQ(rc, 1);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_EQ(w[0].rfind("granulo: error: first line", 0), 0u) << w[0];
  EXPECT_EQ(w[0].back(), '\n');
  EXPECT_EQ(w[0].find('\n'), w[0].size() - 1) << w[0];
}

TEST(ErrorReport, NoMessageWhenTheBodySucceeds)
{
  int        rc = -1;
  const auto w  = writes_of([] { return 0; }, rc);
  EXPECT_EQ(rc, 0);
  EXPECT_TRUE(w.empty());
}
