// SPDX-License-Identifier: MIT
// The analytic cases: one registration line per case file.
#include "bench/cases/analytic_case.h"
#include "bench/cases/case_factories.h"

namespace jb {

std::vector<std::unique_ptr<AnalyticCase>> AllCases() {
  std::vector<std::unique_ptr<AnalyticCase>> cases;
  AddPureBendingCases(&cases);
  AddCantileverTipLoadCases(&cases);
  AddRigidLinksPivotCases(&cases);
  AddPivotSpringEndMomentCases(&cases);
  AddPrismaticStopCases(&cases);
  AddCylindricalJointCases(&cases);
  AddCurvedCantileverCases(&cases);
  AddBucklingCases(&cases);
  AddElasticaCases(&cases);
  AddTwoLinkPivotCases(&cases);
  AddUniversalTwoSpringsCases(&cases);
  AddBallChainObliqueCases(&cases);
  AddShearSoftColumnCases(&cases);
  return cases;
}

std::unique_ptr<AnalyticCase> MakeCase(const std::string& name) {
  for (auto& c : AllCases())
    if (c->Name() == name) return std::move(c);
  return nullptr;
}

std::vector<std::string> CaseNames() {
  std::vector<std::string> names;
  for (const auto& c : AllCases()) names.push_back(c->Name());
  return names;
}

}  // namespace jb
