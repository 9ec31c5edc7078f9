// SPDX-License-Identifier: MIT
// The test runner: doctest's main, and a listener that tells the tests' temporary folders (TempDir in TestHelpers.h)
// which test runs and whether it has failed, so that a failed test's files are kept.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include "TestHelpers.h"

namespace {
struct CurrentTestListener : doctest::IReporter {
    explicit CurrentTestListener(const doctest::ContextOptions&) {}
    void test_case_start(const doctest::TestCaseData& t) override {
        dpm::test::currentTest() = {t.m_name, false};
    }
    void log_assert(const doctest::AssertData& a) override {
        if (a.m_failed && !(a.m_at & doctest::assertType::is_warn)) dpm::test::currentTest().failed = true;
    }
    void test_case_exception(const doctest::TestCaseException&) override { dpm::test::currentTest().failed = true; }
    void report_query(const doctest::QueryData&) override {}
    void test_run_start() override {}
    void test_run_end(const doctest::TestRunStats&) override {}
    void test_case_reenter(const doctest::TestCaseData&) override {}
    void test_case_end(const doctest::CurrentTestCaseStats&) override {}
    void subcase_start(const doctest::SubcaseSignature&) override {}
    void subcase_end() override {}
    void log_message(const doctest::MessageData&) override {}
    void test_case_skipped(const doctest::TestCaseData&) override {}
};
} // namespace

REGISTER_LISTENER("current-test", 1, CurrentTestListener);
